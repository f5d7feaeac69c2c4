#include "core/dds/validation.h"

#include <cmath>
#include <span>

#include "core/dds/chunk_view.h"
#include "core/dds/node.h"
#include "core/dds/sequence.h"
#include "core/replay/chunk_validation.h"
#include "core/replay/step_flags.h"

namespace apprentice::dds {
namespace {

// The DDS-free step flags every process uses are the wire's (proto/trajectory.idl).
static_assert(replay::step_flags::kFirst == apprentice_msg_kStepFirst);
static_assert(replay::step_flags::kTerminated == apprentice_msg_kStepTerminated);
static_assert(replay::step_flags::kTruncated == apprentice_msg_kStepTruncated);

using std::nullopt;

Rejection Reject(RejectReason reason, std::string detail) { return {reason, std::move(detail)}; }

template <typename Seq>
bool AllFinite(const Seq& seq) {
  for (float v : View(seq))
    if (!std::isfinite(v)) return false;
  return true;
}

bool Finite(double v) { return std::isfinite(v); }

std::optional<Rejection> CheckLength(std::string_view field, uint64_t actual, uint64_t expected) {
  if (actual == expected) return nullopt;
  return Reject(RejectReason::kLengthMismatch, std::string(field) + " has " +
                                                   std::to_string(actual) + " values, expected " +
                                                   std::to_string(expected));
}

std::optional<Rejection> CheckDim(std::string_view field, uint32_t dim, uint32_t expected,
                                  uint32_t max_dim) {
  if (dim == 0 || dim > max_dim)
    return Reject(RejectReason::kBadDimensions, std::string(field) + " " + std::to_string(dim) +
                                                    " outside [1, " + std::to_string(max_dim) +
                                                    "]");
  if (expected != 0 && dim != expected)
    return Reject(RejectReason::kBadDimensions, std::string(field) + " " + std::to_string(dim) +
                                                    ", this run expects " +
                                                    std::to_string(expected));
  return nullopt;
}

std::optional<Rejection> CheckNamedValues(const dds_sequence_apprentice_msg_NamedValue& values) {
  if (values._length > 4096) return Reject(RejectReason::kTooLarge, "too many named values");
  for (const auto& v : View(values))
    if (!Finite(v.value)) return Reject(RejectReason::kNonFinite, "named value not finite");
  return nullopt;
}

// Reads each group in turn, returning the first rejection.
#define APPRENTICE_CHECK(expr)           \
  do {                                   \
    if (auto r_ = (expr); r_) return r_; \
  } while (0)

}  // namespace

uint64_t RejectCounters::Total() const {
  uint64_t total = 0;
  for (const auto& c : counts_) total += c.load();
  return total;
}

std::vector<std::pair<std::string, uint64_t>> RejectCounters::Snapshot() const {
  std::vector<std::pair<std::string, uint64_t>> out;
  for (int i = 0; i < static_cast<int>(RejectReason::kCount); ++i)
    out.emplace_back(std::string(RejectReasonName(static_cast<RejectReason>(i))),
                     counts_[i].load());
  return out;
}

std::optional<Rejection> CheckRunId(const Header& header, std::string_view run_id) {
  if (GetString(header.run_id) != run_id)
    return Reject(RejectReason::kWrongRun, "run id '" + std::string(GetString(header.run_id)) +
                                               "', expected '" + std::string(run_id) + "'");
  if (GetString(header.sender_id).empty())
    return Reject(RejectReason::kBadField, "empty sender id");
  return nullopt;
}

namespace {
std::atomic<int64_t> max_clock_skew_ns{int64_t{300} * 1'000'000'000};
}  // namespace

void SetMaxClockSkew(std::chrono::nanoseconds skew) { max_clock_skew_ns = skew.count(); }
std::chrono::nanoseconds MaxClockSkew() {
  return std::chrono::nanoseconds(max_clock_skew_ns.load());
}

std::optional<Rejection> CheckIncarnation(const Header& header) {
  const uint64_t limit =
      static_cast<uint64_t>(NowNs()) + static_cast<uint64_t>(max_clock_skew_ns.load());
  if (header.incarnation <= limit) return nullopt;
  return Reject(RejectReason::kFutureIncarnation,
                "incarnation of " + std::string(GetString(header.sender_id)) + " is " +
                    std::to_string((header.incarnation - limit) / 1'000'000'000) +
                    " s beyond now + the clock skew bound");
}

std::optional<Rejection> SequenceTracker::Check(const Header& header) {
  APPRENTICE_CHECK(CheckIncarnation(header));
  const std::string_view sender = GetString(header.sender_id);
  auto it = last_.find(sender);
  if (it == last_.end()) {
    last_.emplace(std::string(sender), SenderState{header.incarnation, header.seq});
    return nullopt;
  }
  SenderState& state = it->second;
  if (header.incarnation > state.incarnation) {  // the sender restarted
    state = {header.incarnation, header.seq};
    return nullopt;
  }
  if (header.incarnation < state.incarnation)
    return Reject(RejectReason::kStaleSender,
                  "sample from an older incarnation of " + std::string(sender));
  if (header.seq == state.seq)
    return Reject(RejectReason::kDuplicate, "duplicate seq " + std::to_string(header.seq));
  if (header.seq < state.seq)
    return Reject(RejectReason::kOutOfOrder,
                  "seq " + std::to_string(header.seq) + " after " + std::to_string(state.seq));
  state.seq = header.seq;
  return nullopt;
}

// The chunk's content is checked by the one chunk validation (core/replay/chunk_validation.h),
// with the same reasons.
std::optional<Rejection> CheckContent(const TrajectoryChunk& s, const ValidationLimits& l) {
  const auto bad = replay::ValidateChunk(ViewOf(s), {.obs_dim = l.obs_dim,
                                                     .act_dim = l.act_dim,
                                                     .max_dim = l.max_dim,
                                                     .max_steps = l.max_chunk_steps});
  if (!bad) return nullopt;
  return Reject(bad->reason, bad->message);
}

std::optional<Rejection> CheckContent(const EpisodeResult& s, const ValidationLimits&) {
  if (!Finite(s.dense_return) || !Finite(s.sparse_return))
    return Reject(RejectReason::kNonFinite, "episode return not finite");
  return nullopt;
}

namespace {
template <typename W>
std::optional<Rejection> CheckWeights(const W& s, const ValidationLimits& l, uint64_t expected_hash,
                                      const dds_sequence_float& mean, const dds_sequence_float& var,
                                      double count) {
  if (s.parameters._length == 0) return Reject(RejectReason::kBadDimensions, "no parameters");
  if (s.parameters._length > l.max_parameters)
    return Reject(RejectReason::kTooLarge, std::to_string(s.parameters._length) + " parameters");
  if (s.layout == nullptr) return Reject(RejectReason::kBadField, "no layout");
  if (expected_hash != 0 && s.layout_hash != expected_hash)
    return Reject(RejectReason::kLayoutMismatch, "layout hash differs from this run's network");
  APPRENTICE_CHECK(CheckLength("normaliser variance", var._length, mean._length));
  if (!AllFinite(s.parameters) || !AllFinite(mean) || !AllFinite(var) || !Finite(count))
    return Reject(RejectReason::kNonFinite, "weights hold NaN or infinity");
  for (float v : View(var))
    if (v < 0) return Reject(RejectReason::kBadField, "negative normaliser variance");
  if (count < 0) return Reject(RejectReason::kBadField, "negative normaliser count");
  return nullopt;
}
}  // namespace

std::optional<Rejection> CheckContent(const PolicyWeights& s, const ValidationLimits& l) {
  if (l.obs_dim != 0 && s.obs_mean._length != 0)
    APPRENTICE_CHECK(CheckLength("obs_mean", s.obs_mean._length, l.obs_dim));
  return CheckWeights(s, l, l.policy_layout_hash, s.obs_mean, s.obs_var, s.obs_count);
}

std::optional<Rejection> CheckContent(const DiscriminatorWeights& s, const ValidationLimits& l) {
  return CheckWeights(s, l, l.discriminator_layout_hash, s.input_mean, s.input_var, s.input_count);
}

std::optional<Rejection> CheckContent(const SampleRequest& s, const ValidationLimits& l) {
  if (s.batch_size == 0 || s.batch_size > l.max_batch_size)
    return Reject(RejectReason::kBadDimensions, "batch_size " + std::to_string(s.batch_size));
  if (s.sequence_length < 2 || s.sequence_length > l.max_sequence_length)
    return Reject(RejectReason::kBadDimensions,
                  "sequence_length " + std::to_string(s.sequence_length));
  if (GetString(s.table).empty()) return Reject(RejectReason::kBadField, "empty table name");
  if (!(s.min_demo_fraction >= 0.0f && s.min_demo_fraction <= 1.0f))
    return Reject(RejectReason::kBadField, "min_demo_fraction outside [0, 1]");
  return nullopt;
}

std::optional<Rejection> CheckContent(const SampleReply& s, const ValidationLimits& l) {
  if (s.status < apprentice_msg_SAMPLE_OK || s.status > apprentice_msg_SAMPLE_SHUTTING_DOWN)
    return Reject(RejectReason::kBadField, "unknown sample status");
  if (s.status != apprentice_msg_SAMPLE_OK) return nullopt;  // carries no data
  if (s.batch_size == 0 || s.batch_size > l.max_batch_size)
    return Reject(RejectReason::kBadDimensions, "batch_size " + std::to_string(s.batch_size));
  if (s.sequence_length < 2 || s.sequence_length > l.max_sequence_length)
    return Reject(RejectReason::kBadDimensions,
                  "sequence_length " + std::to_string(s.sequence_length));
  APPRENTICE_CHECK(CheckDim("obs_dim", s.obs_dim, l.obs_dim, l.max_dim));
  APPRENTICE_CHECK(CheckDim("act_dim", s.act_dim, l.act_dim, l.max_dim));
  const uint64_t b = s.batch_size, rows = s.sequence_length, steps = s.sequence_length - 1;
  APPRENTICE_CHECK(CheckLength("keys", s.keys._length, b));
  APPRENTICE_CHECK(CheckLength("probabilities", s.probabilities._length, b));
  APPRENTICE_CHECK(CheckLength("importance_weights", s.importance_weights._length, b));
  APPRENTICE_CHECK(CheckLength("is_demo", s.is_demo._length, b));
  APPRENTICE_CHECK(CheckLength("lengths", s.lengths._length, b));
  APPRENTICE_CHECK(CheckLength("policy_versions", s.policy_versions._length, b));
  APPRENTICE_CHECK(CheckLength("observations", s.observations._length, b * rows * s.obs_dim));
  APPRENTICE_CHECK(CheckLength("actions", s.actions._length, b * steps * s.act_dim));
  APPRENTICE_CHECK(CheckLength("rewards", s.rewards._length, b * steps));
  APPRENTICE_CHECK(CheckLength("dense_rewards", s.dense_rewards._length, b * steps));
  APPRENTICE_CHECK(CheckLength("step_flags", s.step_flags._length, b * steps));
  if (s.behaviour_log_probs._length != 0)
    APPRENTICE_CHECK(CheckLength("behaviour_log_probs", s.behaviour_log_probs._length, b * steps));
  for (uint32_t len : View(s.lengths))
    if (len == 0 || len > steps)
      return Reject(RejectReason::kBadField, "sequence length out of range");
  if (!AllFinite(s.probabilities) || !AllFinite(s.importance_weights) ||
      !AllFinite(s.observations) || !AllFinite(s.actions) || !AllFinite(s.rewards) ||
      !AllFinite(s.dense_rewards) || !AllFinite(s.behaviour_log_probs))
    return Reject(RejectReason::kNonFinite, "sample reply holds NaN or infinity");
  for (float p : View(s.probabilities))
    if (p < 0.0f || p > 1.0f) return Reject(RejectReason::kBadField, "probability outside [0, 1]");
  for (float w : View(s.importance_weights))
    if (w < 0.0f) return Reject(RejectReason::kBadField, "negative importance weight");
  return nullopt;
}

std::optional<Rejection> CheckContent(const PriorityUpdate& s, const ValidationLimits& l) {
  APPRENTICE_CHECK(CheckLength("priorities", s.priorities._length, s.keys._length));
  if (s.keys._length > l.max_priority_updates)
    return Reject(RejectReason::kTooLarge, std::to_string(s.keys._length) + " priority updates");
  if (!AllFinite(s.priorities)) return Reject(RejectReason::kNonFinite, "priority not finite");
  for (float p : View(s.priorities))
    if (p < 0.0f) return Reject(RejectReason::kBadField, "negative priority");
  return nullopt;
}

std::optional<Rejection> CheckContent(const ReplayLimiterCounts& s, const ValidationLimits&) {
  // 64: kMaxReplayShards (core/replay/shards.h, which core/dds does not depend on).
  if (s.shards < 2 || s.shards > 64 || s.shard >= s.shards)
    return Reject(RejectReason::kBadField,
                  "shard " + std::to_string(s.shard) + " of " + std::to_string(s.shards));
  if (GetString(s.table).empty()) return Reject(RejectReason::kBadField, "no table name");
  return nullopt;
}

std::optional<Rejection> CheckContent(const RunConfig& s, const ValidationLimits& l) {
  if (s.config_yaml == nullptr) return Reject(RejectReason::kBadField, "no config text");
  if (strnlen(s.config_yaml, l.max_config_bytes + 1) > l.max_config_bytes)
    return Reject(RejectReason::kTooLarge, "config text too long");
  return nullopt;
}

std::optional<Rejection> CheckContent(const Control& s, const ValidationLimits&) {
  if (s.command < apprentice_msg_CONTROL_PAUSE || s.command > apprentice_msg_CONTROL_STOP)
    return Reject(RejectReason::kBadField, "unknown control command");
  return nullopt;
}

std::optional<Rejection> CheckContent(const LearnerStats& s, const ValidationLimits&) {
  if (!Finite(s.updates_per_s) || !Finite(s.critic_loss) || !Finite(s.actor_loss) ||
      !Finite(s.mean_q) || !Finite(s.mean_abs_td_error) || !Finite(s.priority_mean) ||
      !Finite(s.sample_wait_fraction))
    return Reject(RejectReason::kNonFinite, "learner stats not finite");
  return CheckNamedValues(s.extra);
}

std::optional<Rejection> CheckContent(const ActorStats& s, const ValidationLimits&) {
  if (!Finite(s.env_steps_per_s) || !Finite(s.mean_dense_return) || !Finite(s.mean_sparse_return) ||
      !Finite(s.publish_wait_s))
    return Reject(RejectReason::kNonFinite, "actor stats not finite");
  return CheckNamedValues(s.extra);
}

std::optional<Rejection> CheckContent(const ReplayStats& s, const ValidationLimits&) {
  if (!Finite(s.inserts_per_s) || !Finite(s.samples_per_s) || !Finite(s.priority_mean) ||
      !Finite(s.priority_max))
    return Reject(RejectReason::kNonFinite, "replay stats not finite");
  APPRENTICE_CHECK(CheckNamedValues(s.rejects));
  return CheckNamedValues(s.extra);
}

std::optional<Rejection> CheckContent(const DiscriminatorStats& s, const ValidationLimits&) {
  if (!Finite(s.loss) || !Finite(s.expert_accuracy) || !Finite(s.policy_accuracy) ||
      !Finite(s.mean_shaped_reward))
    return Reject(RejectReason::kNonFinite, "discriminator stats not finite");
  return CheckNamedValues(s.extra);
}

}  // namespace apprentice::dds
