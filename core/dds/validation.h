// Validation of every received sample before use. A sample from another run, a duplicate or
// out-of-order one, or one whose lengths, dimensions or values are wrong is rejected and
// counted by reason; nothing received can crash a receiver.
#pragma once

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/common/reject_reason.h"
#include "core/dds/topics.h"

namespace apprentice::dds {

// The project's one list of reasons (core/common/reject_reason.h).
using apprentice::RejectReason;
using apprentice::RejectReasonName;

// Thread-safe counters, one per reason.
class RejectCounters {
 public:
  void Add(RejectReason reason) { counts_[static_cast<int>(reason)].fetch_add(1); }
  uint64_t Get(RejectReason reason) const { return counts_[static_cast<int>(reason)].load(); }
  uint64_t Total() const;
  // (reason name, count) for every reason, in enum order.
  std::vector<std::pair<std::string, uint64_t>> Snapshot() const;

 private:
  std::array<std::atomic<uint64_t>, static_cast<int>(RejectReason::kCount)> counts_{};
};

struct Rejection {
  RejectReason reason;
  std::string detail;
};

// Bounds for content checks. A zero dimension or hash means "any" (but still consistent).
struct ValidationLimits {
  uint32_t obs_dim = 0;
  uint32_t act_dim = 0;
  uint32_t max_dim = 4096;
  uint32_t max_chunk_steps = 4096;
  uint32_t max_batch_size = 16384;
  uint32_t max_sequence_length = 1024;
  uint64_t max_parameters = 64ull << 20;
  uint64_t policy_layout_hash = 0;
  uint64_t discriminator_layout_hash = 0;
  uint64_t max_config_bytes = 1u << 20;
  uint32_t max_priority_updates = 1u << 20;
};

// Content checks, one per topic type: nullopt when the sample is well formed.
std::optional<Rejection> CheckContent(const TrajectoryChunk& s, const ValidationLimits& l);
std::optional<Rejection> CheckContent(const EpisodeResult& s, const ValidationLimits& l);
std::optional<Rejection> CheckContent(const PolicyWeights& s, const ValidationLimits& l);
std::optional<Rejection> CheckContent(const DiscriminatorWeights& s, const ValidationLimits& l);
std::optional<Rejection> CheckContent(const SampleRequest& s, const ValidationLimits& l);
std::optional<Rejection> CheckContent(const SampleReply& s, const ValidationLimits& l);
std::optional<Rejection> CheckContent(const PriorityUpdate& s, const ValidationLimits& l);
std::optional<Rejection> CheckContent(const ReplayLimiterCounts& s, const ValidationLimits& l);
std::optional<Rejection> CheckContent(const RunConfig& s, const ValidationLimits& l);
std::optional<Rejection> CheckContent(const Control& s, const ValidationLimits& l);
std::optional<Rejection> CheckContent(const LearnerStats& s, const ValidationLimits& l);
std::optional<Rejection> CheckContent(const ActorStats& s, const ValidationLimits& l);
std::optional<Rejection> CheckContent(const ReplayStats& s, const ValidationLimits& l);
std::optional<Rejection> CheckContent(const DiscriminatorStats& s, const ValidationLimits& l);

// The largest clock skew tolerated between hosts (dds.max_clock_skew_s, default 300 s): an
// incarnation (a sender's start time, core/dds/node.h) later than now + this is rejected, so one
// forged header with a huge incarnation cannot make the real sender's samples look stale forever.
// Process-wide: every process sets it once from its run config.
void SetMaxClockSkew(std::chrono::nanoseconds skew);
std::chrono::nanoseconds MaxClockSkew();
std::optional<Rejection> CheckIncarnation(const Header& header);

// Per-sender sequence numbers: rejects duplicates, reordering, stale incarnations and
// incarnations from the future (CheckIncarnation).
// Not thread-safe; one per reader.
class SequenceTracker {
 public:
  std::optional<Rejection> Check(const Header& header);
  size_t senders() const { return last_.size(); }

 private:
  struct SenderState {
    uint64_t incarnation;
    uint64_t seq;
  };
  std::map<std::string, SenderState, std::less<>> last_;
};

// Header check (run id) + content check + sequence check, in that order, so a malformed
// sample never advances the sender's sequence. Not thread-safe; one per reader.
template <typename T>
class Validator {
 public:
  Validator(std::string run_id, ValidationLimits limits, RejectCounters* counters)
      : run_id_(std::move(run_id)), limits_(limits), counters_(counters) {}

  bool Accept(const T& sample) {
    std::optional<Rejection> r = CheckHeader(sample.header);
    if (!r) r = CheckContent(sample, limits_);
    if (!r) r = sequence_.Check(sample.header);
    if (!r) {
      ++accepted_;
      return true;
    }
    if (counters_ != nullptr) counters_->Add(r->reason);
    last_rejection_ = std::move(*r);
    ++rejected_;
    return false;
  }

  ValidationLimits& limits() { return limits_; }
  uint64_t accepted() const { return accepted_; }
  uint64_t rejected() const { return rejected_; }
  const std::optional<Rejection>& last_rejection() const { return last_rejection_; }

 private:
  std::optional<Rejection> CheckHeader(const Header& header) const;

  std::string run_id_;
  ValidationLimits limits_;
  RejectCounters* counters_;
  SequenceTracker sequence_;
  uint64_t accepted_ = 0;
  uint64_t rejected_ = 0;
  std::optional<Rejection> last_rejection_;
};

std::optional<Rejection> CheckRunId(const Header& header, std::string_view run_id);

template <typename T>
std::optional<Rejection> Validator<T>::CheckHeader(const Header& header) const {
  return CheckRunId(header, run_id_);
}

}  // namespace apprentice::dds
