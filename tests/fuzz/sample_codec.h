// The fuzz-input encoding of DDS samples, shared by the validation target and the seed
// generator: u8 topic · the struct's bytes (every scalar field) · for each sequence and unbounded
// string, in field order, u32 length · the elements. Decoding never trusts the struct's bytes for
// pointers: each sequence gets a buffer of its own with exactly `length` elements (as a DDS
// reader would deliver it), each bounded string is NUL-terminated and each bool is 0 or 1, so
// what reaches the validator is a sample DDS could deliver, with fuzzed counts and contents.
#pragma once

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <deque>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "core/dds/topics.h"

namespace apprentice::fuzz {

// Elements per sequence at most: enough for every bound of ValidationLimits to be crossed.
inline constexpr uint32_t kMaxElements = 1u << 18;

class SampleDecoder {
 public:
  explicit SampleDecoder(std::string_view in) : in_(in) {}
  void Raw(void* p, size_t n) {
    if (n == 0) return;
    const size_t k = std::min(n, in_.size());
    if (k != 0) std::memcpy(p, in_.data(), k);
    std::memset(static_cast<char*>(p) + k, 0, n - k);
    in_.remove_prefix(k);
  }
  template <size_t N>
  void Str(char (&s)[N]) {
    s[N - 1] = '\0';
  }
  void Str(char*& s) {
    uint32_t n = 0;
    Raw(&n, sizeof n);
    n = std::min<uint32_t>(n, kMaxElements);
    std::string& owned = strings_.emplace_back(n, '\0');
    Raw(owned.data(), n);
    owned.resize(std::strlen(owned.c_str()));
    s = owned.data();
  }
  void Bool(bool& b) {
    unsigned char c;
    std::memcpy(&c, &b, 1);
    b = (c & 1) != 0;
  }
  // DDS rejects an enum value beyond the last enumerator before delivery.
  template <typename E>
  void Enum(E& e, uint32_t count) {
    uint32_t v;
    static_assert(sizeof e == sizeof v);
    std::memcpy(&v, &e, sizeof v);
    v %= count;
    std::memcpy(&e, &v, sizeof v);
  }
  template <typename Seq>
  void Seq(Seq& s) {
    using T = std::remove_pointer_t<decltype(s._buffer)>;
    uint32_t n = 0;
    Raw(&n, sizeof n);
    n = std::min<uint32_t>(n, kMaxElements);
    std::vector<unsigned char>& owned = buffers_.emplace_back(size_t{n} * sizeof(T) + 1);
    Raw(owned.data(), size_t{n} * sizeof(T));
    s._maximum = s._length = n;
    s._buffer = n ? reinterpret_cast<T*>(owned.data()) : nullptr;
    s._release = false;
    if constexpr (std::is_same_v<T, dds::NamedValue>)
      for (uint32_t i = 0; i < n; ++i) Str(s._buffer[i].name);
  }

 private:
  std::string_view in_;
  std::deque<std::string> strings_;
  std::deque<std::vector<unsigned char>> buffers_;
};

class SampleEncoder {
 public:
  void Raw(const void* p, size_t n) { out_.append(static_cast<const char*>(p), n); }
  template <size_t N>
  void Str(char (&)[N]) {}
  void Str(char*& s) {
    const uint32_t n = s ? static_cast<uint32_t>(std::strlen(s)) : 0;
    Raw(&n, sizeof n);
    Raw(s, n);
  }
  void Bool(bool&) {}
  template <typename E>
  void Enum(E&, uint32_t) {}
  template <typename Seq>
  void Seq(Seq& s) {
    Raw(&s._length, sizeof s._length);
    Raw(s._buffer, size_t{s._length} * sizeof(*s._buffer));
  }
  const std::string& str() const { return out_; }

 private:
  std::string out_;
};

// The non-scalar fields of each topic type, in the order the encoding lists them.
template <typename V>
void Fields(V& v, dds::Header& h) {
  v.Str(h.run_id);
  v.Str(h.sender_id);
}
template <typename V>
void Fields(V& v, dds::TrajectoryChunk& s) {
  Fields(v, s.header);
  v.Bool(s.evaluation);
  v.Seq(s.observations);
  v.Seq(s.actions);
  v.Seq(s.rewards);
  v.Seq(s.dense_rewards);
  v.Seq(s.behaviour_log_probs);
  v.Seq(s.step_flags);
  v.Seq(s.boundary_steps);
  v.Seq(s.boundary_next_observations);
}
template <typename V>
void Fields(V& v, dds::EpisodeResult& s) {
  Fields(v, s.header);
  v.Bool(s.terminated);
  v.Bool(s.success);
  v.Bool(s.evaluation);
}
template <typename V>
void Fields(V& v, dds::PolicyWeights& s) {
  Fields(v, s.header);
  v.Str(s.algorithm);
  v.Str(s.layout);
  v.Seq(s.parameters);
  v.Seq(s.obs_mean);
  v.Seq(s.obs_var);
}
template <typename V>
void Fields(V& v, dds::DiscriminatorWeights& s) {
  Fields(v, s.header);
  v.Str(s.layout);
  v.Seq(s.parameters);
  v.Seq(s.input_mean);
  v.Seq(s.input_var);
}
template <typename V>
void Fields(V& v, dds::SampleRequest& s) {
  Fields(v, s.header);
  v.Str(s.table);
}
template <typename V>
void Fields(V& v, dds::SampleReply& s) {
  Fields(v, s.header);
  v.Str(s.requester_id);
  v.Enum(s.status, 4);
  v.Str(s.message);
  v.Str(s.table);
  v.Seq(s.keys);
  v.Seq(s.probabilities);
  v.Seq(s.importance_weights);
  v.Seq(s.is_demo);
  v.Seq(s.lengths);
  v.Seq(s.policy_versions);
  v.Seq(s.observations);
  v.Seq(s.actions);
  v.Seq(s.rewards);
  v.Seq(s.dense_rewards);
  v.Seq(s.behaviour_log_probs);
  v.Seq(s.step_flags);
}
template <typename V>
void Fields(V& v, dds::PriorityUpdate& s) {
  Fields(v, s.header);
  v.Str(s.table);
  v.Seq(s.keys);
  v.Seq(s.priorities);
}
template <typename V>
void Fields(V& v, dds::ReplayLimiterCounts& s) {
  Fields(v, s.header);
  v.Str(s.table);
}
template <typename V>
void Fields(V& v, dds::RunConfig& s) {
  Fields(v, s.header);
  v.Str(s.config_yaml);
}
template <typename V>
void Fields(V& v, dds::Control& s) {
  Fields(v, s.header);
  v.Enum(s.command, 4);
  v.Str(s.target);
}
template <typename V>
void Fields(V& v, dds::LearnerStats& s) {
  Fields(v, s.header);
  v.Str(s.algorithm);
  v.Seq(s.extra);
}
template <typename V>
void Fields(V& v, dds::ActorStats& s) {
  Fields(v, s.header);
  v.Bool(s.evaluation);
  v.Seq(s.extra);
}
template <typename V>
void Fields(V& v, dds::ReplayStats& s) {
  Fields(v, s.header);
  v.Seq(s.rejects);
  v.Seq(s.extra);
}
template <typename V>
void Fields(V& v, dds::DiscriminatorStats& s) {
  Fields(v, s.header);
  v.Seq(s.extra);
}

// Topic numbers of the encoding (its first byte, modulo kNumTopics).
template <typename F>
void WithTopic(unsigned index, F&& f) {
  switch (index % 14) {
    case 0:
      return f(dds::TrajectoryChunk{});
    case 1:
      return f(dds::EpisodeResult{});
    case 2:
      return f(dds::PolicyWeights{});
    case 3:
      return f(dds::DiscriminatorWeights{});
    case 4:
      return f(dds::SampleRequest{});
    case 5:
      return f(dds::SampleReply{});
    case 6:
      return f(dds::PriorityUpdate{});
    case 7:
      return f(dds::RunConfig{});
    case 8:
      return f(dds::Control{});
    case 9:
      return f(dds::LearnerStats{});
    case 10:
      return f(dds::ActorStats{});
    case 11:
      return f(dds::ReplayStats{});
    case 12:
      return f(dds::DiscriminatorStats{});
    default:
      return f(dds::ReplayLimiterCounts{});
  }
}

template <typename T>
std::string EncodeSample(unsigned topic, T sample) {
  SampleEncoder e;
  const auto index = static_cast<uint8_t>(topic);
  e.Raw(&index, 1);
  e.Raw(&sample, sizeof sample);
  Fields(e, sample);
  return e.str();
}

}  // namespace apprentice::fuzz
