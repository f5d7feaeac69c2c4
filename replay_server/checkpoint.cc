#include "replay_server/checkpoint.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <type_traits>

#include "core/common/checksummed_file.h"
#include "core/common/error.h"

namespace apprentice::replay {
namespace {

constexpr char kMagic[8] = {'A', 'P', 'R', 'P', 'L', 'A', 'Y', '1'};
constexpr uint32_t kFormatVersion = 1;
constexpr size_t kHeaderSize = 8 + 4 + 4 + 8;

class ByteWriter {
 public:
  template <typename T>
  void Put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    const auto* p = reinterpret_cast<const char*>(&v);
    bytes_.insert(bytes_.end(), p, p + sizeof(T));
  }
  template <typename T>
  void PutVec(const std::vector<T>& v) {
    Put<uint64_t>(v.size());
    const auto* p = reinterpret_cast<const char*>(v.data());
    bytes_.insert(bytes_.end(), p, p + v.size() * sizeof(T));
  }
  void PutString(const std::string& s) {
    Put<uint64_t>(s.size());
    bytes_.insert(bytes_.end(), s.begin(), s.end());
  }
  std::vector<char>& bytes() { return bytes_; }

 private:
  std::vector<char> bytes_;
};

class ByteReader {
 public:
  ByteReader(const char* data, size_t size, const std::string& path)
      : data_(data), size_(size), path_(path) {}
  template <typename T>
  T Get() {
    T v;
    Need(sizeof(T));
    std::memcpy(&v, data_ + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  template <typename T>
  std::vector<T> GetVec() {
    const uint64_t n = Get<uint64_t>();
    if (n > (size_ - pos_) / sizeof(T)) Fail("array length beyond the payload");
    std::vector<T> v(n);
    std::memcpy(v.data(), data_ + pos_, n * sizeof(T));
    pos_ += n * sizeof(T);
    return v;
  }
  std::string GetString() {
    const uint64_t n = Get<uint64_t>();
    Need(n);
    std::string s(data_ + pos_, n);
    pos_ += n;
    return s;
  }
  bool done() const { return pos_ == size_; }
  [[noreturn]] void Fail(const std::string& what) const {
    throw Error(ErrorCode::kCorrupt, path_ + ": replay checkpoint: " + what);
  }

 private:
  void Need(uint64_t n) const {
    if (n > size_ - pos_) Fail("payload ends early");
  }
  const char* data_;
  size_t size_;
  size_t pos_ = 0;
  const std::string& path_;
};

void PutTable(ByteWriter& w, const TableState& t) {
  const TableOptions& o = t.options;
  w.PutString(o.name);
  w.PutString(o.selector);
  w.Put<uint32_t>(o.obs_dim);
  w.Put<uint32_t>(o.act_dim);
  w.Put<uint64_t>(o.capacity);
  w.Put<double>(o.alpha);
  w.Put<uint8_t>(o.store_log_probs ? 1 : 0);
  const StorageSnapshot& s = t.storage;
  w.Put<uint64_t>(s.demo_count);
  w.Put<uint64_t>(s.oldest_key);
  w.Put<uint64_t>(s.next_key);
  w.PutVec(s.observations);
  w.PutVec(s.actions);
  w.PutVec(s.rewards);
  w.PutVec(s.dense_rewards);
  w.PutVec(s.log_probs);
  w.PutVec(s.flags);
  w.PutVec(s.policy_versions);
  w.PutVec(s.boundary_owner);
  w.PutVec(s.boundary_successor);
  w.PutVec(s.boundary_next_obs);
  w.Put<uint64_t>(s.streams.size());
  for (const auto& st : s.streams) {
    w.PutString(st.id);
    w.Put<uint64_t>(st.episode_id);
    w.Put<uint64_t>(st.last_key);
  }
  w.PutVec(t.weights);
  w.Put<double>(t.max_priority);
  w.Put<uint64_t>(t.limiter_inserts);
  w.Put<uint64_t>(t.limiter_samples);
  w.Put<uint64_t>(t.limiter_deletes);
  const TableStats& st = t.stats;
  for (uint64_t v : {st.total_inserts, st.chunks_inserted, st.chunks_linked, st.evicted,
                     st.stale_dropped, st.total_samples, st.batches, st.not_ready,
                     st.bad_requests, st.rate_limiter_waits, st.priority_updates,
                     st.evicted_key_updates, st.invalid_priority_updates}) {
    w.Put<uint64_t>(v);
  }
  w.Put<uint32_t>(kNumRejectReasons);
  for (uint64_t r : st.rejects) w.Put<uint64_t>(r);
}

TableState GetTable(ByteReader& r) {
  TableState t;
  TableOptions& o = t.options;
  o.name = r.GetString();
  o.selector = r.GetString();
  o.obs_dim = r.Get<uint32_t>();
  o.act_dim = r.Get<uint32_t>();
  o.capacity = r.Get<uint64_t>();
  o.alpha = r.Get<double>();
  o.store_log_probs = r.Get<uint8_t>() != 0;
  StorageSnapshot& s = t.storage;
  s.layout.obs_dim = o.obs_dim;
  s.layout.act_dim = o.act_dim;
  s.layout.capacity = o.capacity;
  s.layout.store_log_probs = o.store_log_probs;
  s.demo_count = r.Get<uint64_t>();
  s.layout.demo_capacity = s.demo_count;
  s.oldest_key = r.Get<uint64_t>();
  s.next_key = r.Get<uint64_t>();
  s.observations = r.GetVec<float>();
  s.actions = r.GetVec<float>();
  s.rewards = r.GetVec<float>();
  s.dense_rewards = r.GetVec<float>();
  s.log_probs = r.GetVec<float>();
  s.flags = r.GetVec<uint8_t>();
  s.policy_versions = r.GetVec<uint32_t>();
  s.boundary_owner = r.GetVec<uint64_t>();
  s.boundary_successor = r.GetVec<uint64_t>();
  s.boundary_next_obs = r.GetVec<float>();
  const uint64_t streams = r.Get<uint64_t>();
  for (uint64_t i = 0; i < streams; ++i) {
    StorageSnapshot::Stream st;
    st.id = r.GetString();
    st.episode_id = r.Get<uint64_t>();
    st.last_key = r.Get<uint64_t>();
    s.streams.push_back(std::move(st));
  }
  t.weights = r.GetVec<float>();
  t.max_priority = r.Get<double>();
  t.limiter_inserts = r.Get<uint64_t>();
  t.limiter_samples = r.Get<uint64_t>();
  t.limiter_deletes = r.Get<uint64_t>();
  TableStats& st = t.stats;
  st.name = o.name;
  for (uint64_t* v : {&st.total_inserts, &st.chunks_inserted, &st.chunks_linked, &st.evicted,
                      &st.stale_dropped, &st.total_samples, &st.batches, &st.not_ready,
                      &st.bad_requests, &st.rate_limiter_waits, &st.priority_updates,
                      &st.evicted_key_updates, &st.invalid_priority_updates}) {
    *v = r.Get<uint64_t>();
  }
  const uint32_t reasons = r.Get<uint32_t>();
  for (uint32_t i = 0; i < reasons; ++i) {
    const uint64_t v = r.Get<uint64_t>();
    if (i < static_cast<uint32_t>(kNumRejectReasons)) st.rejects[i] = v;
  }
  return t;
}



}  // namespace

uint64_t Fnv1a64Update(uint64_t hash, const void* data, size_t size) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (size_t i = 0; i < size; ++i) {
    hash ^= p[i];
    hash *= 1099511628211ULL;
  }
  return hash;
}

void WriteCheckpoint(const std::string& path, const std::vector<TableState>& tables) {
  ByteWriter payload;
  for (const TableState& t : tables) PutTable(payload, t);
  const std::vector<char>& body = payload.bytes();
  ByteWriter head;
  for (char c : kMagic) head.Put<char>(c);
  head.Put<uint32_t>(kFormatVersion);
  head.Put<uint32_t>(static_cast<uint32_t>(tables.size()));
  head.Put<uint64_t>(body.size());
  const uint64_t checksum = Fnv1a64Update(kFnvOffset, body.data(), body.size());

  WriteFileAtomically(path, {std::string_view(head.bytes().data(), head.bytes().size()),
                             std::string_view(body.data(), body.size()),
                             std::string_view(reinterpret_cast<const char*>(&checksum), sizeof checksum)});
}

std::vector<TableState> ReadCheckpoint(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(ErrorCode::kIo, path + ": cannot open replay checkpoint");
  std::vector<char> file((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto corrupt = [&](const std::string& what) {
    throw Error(ErrorCode::kCorrupt, path + ": replay checkpoint: " + what);
  };
  if (file.size() < kHeaderSize + 8) corrupt("truncated (" + std::to_string(file.size()) + " bytes)");
  if (std::memcmp(file.data(), kMagic, 8) != 0) corrupt("bad magic: not a replay checkpoint");
  ByteReader header(file.data() + 8, kHeaderSize - 8, path);
  const uint32_t version = header.Get<uint32_t>();
  const uint32_t count = header.Get<uint32_t>();
  const uint64_t payload = header.Get<uint64_t>();
  if (version != kFormatVersion) corrupt("unknown format version " + std::to_string(version));
  if (payload != file.size() - kHeaderSize - 8) {
    corrupt("truncated or padded: header says " + std::to_string(payload) +
            " payload bytes, file has " + std::to_string(file.size() - kHeaderSize - 8));
  }
  const char* body = file.data() + kHeaderSize;
  uint64_t stored = 0;
  std::memcpy(&stored, body + payload, sizeof(stored));
  if (Fnv1a64Update(kFnvOffset, body, payload) != stored) corrupt("checksum mismatch");
  ByteReader r(body, payload, path);
  std::vector<TableState> tables;
  for (uint32_t i = 0; i < count; ++i) tables.push_back(GetTable(r));
  if (!r.done()) r.Fail("trailing bytes after the last table");
  return tables;
}

}  // namespace apprentice::replay
