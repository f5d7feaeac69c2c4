#include "replay_server/queue_table.h"

#include <limits>

#include "core/common/error.h"

namespace apprentice::replay {
namespace {

StorageLayout QueueLayout(const QueueOptions& o) {
  if (o.max_chunk_steps == 0 || o.max_chunk_steps > o.capacity || o.max_sequence_length < 2 ||
      o.max_batch_size == 0) {
    throw Error(ErrorCode::kInvalidArgument, "queue table '" + o.name +
                                                 "': need 1 <= max_chunk_steps <= capacity, "
                                                 "max_sequence_length >= 2, max_batch_size >= 1");
  }
  StorageLayout l;
  l.obs_dim = o.obs_dim;
  l.act_dim = o.act_dim;
  l.capacity = o.capacity;
  l.store_log_probs = true;  // PPO/TRPO ratios need the behaviour log-probs
  l.link_chunks = false;
  return l;
}

}  // namespace

QueueTable::QueueTable(QueueOptions options)
    : options_(std::move(options)), storage_(QueueLayout(options_)) {
  stats_.name = options_.name;
  stats_.capacity = options_.capacity;
}

QueueTable::~QueueTable() { Close(); }

InsertResult QueueTable::Insert(const ChunkView& chunk) {
  InsertResult result;
  std::optional<ChunkRejection> bad =
      ValidateChunk(chunk, {.obs_dim = options_.obs_dim,
                            .act_dim = options_.act_dim,
                            .max_dim = std::numeric_limits<uint32_t>::max(),  // exact dims
                            .max_steps = options_.max_chunk_steps});
  if (!bad && chunk.evaluation && !options_.accept_evaluation_chunks) {
    bad = ChunkRejection{RejectReason::kEvaluation, "evaluation chunk"};
  }
  std::unique_lock lock(mu_);
  if (!bad && closed_) bad = ChunkRejection{RejectReason::kClosed, "queue closed"};
  if (bad) {
    ++stats_.rejects[static_cast<int>(bad->reason)];
    result.status = bad->reason == RejectReason::kClosed ? Status::kClosed : Status::kRejected;
    result.reason = bad->reason;
    result.message = bad->message;
    return result;
  }
  const AppendResult a = storage_.Append(chunk);
  stats_.total_inserts += a.count;
  stats_.evicted += a.evicted;
  ++stats_.chunks_inserted;
  lock.unlock();
  cv_.notify_all();
  result.first_key = a.first_key;
  result.count = a.count;
  return result;
}

void QueueTable::DropStaleLocked(uint64_t version, uint32_t lag) {
  while (storage_.agent_size() > 0 &&
         static_cast<uint64_t>(storage_.policy_version(storage_.oldest_key())) + lag < version) {
    storage_.PopFront(1);
    ++stats_.stale_dropped;
  }
}

Status QueueTable::Sample(const SampleSpec& spec, uint64_t policy_version, uint32_t max_policy_lag,
                          SampleBatch* out, std::string* message) {
  auto fail = [&](Status s, std::string why) {
    if (message != nullptr) *message = std::move(why);
    return s;
  };
  std::unique_lock lock(mu_);
  if (spec.batch_size == 0 || spec.batch_size > options_.max_batch_size ||
      spec.sequence_length < 2 || spec.sequence_length > options_.max_sequence_length ||
      spec.min_demo_fraction != 0.0f) {
    ++stats_.bad_requests;
    return fail(Status::kBadRequest,
                "queue: batch_size in [1, " + std::to_string(options_.max_batch_size) +
                    "], sequence_length in [2, " + std::to_string(options_.max_sequence_length) +
                    "], no demo fraction");
  }
  auto ready = [&] {
    if (closed_) return true;
    DropStaleLocked(policy_version, max_policy_lag);
    return storage_.agent_size() > 0;
  };
  if (!ready()) {
    ++stats_.rate_limiter_waits;
    if (!cv_.wait_for(lock, spec.timeout, ready)) {
      ++stats_.not_ready;
      return fail(Status::kNotReady,
                  "not ready: no fresh steps for policy version " + std::to_string(policy_version));
    }
  }
  if (closed_) return fail(Status::kClosed, "queue closed");
  const uint32_t n = spec.sequence_length - 1;
  const uint32_t od = options_.obs_dim, ad = options_.act_dim;
  out->Resize(spec.batch_size, spec.sequence_length, od, ad, true);
  out->beta = 1.0;
  uint32_t count = 0;
  while (count < spec.batch_size) {
    DropStaleLocked(policy_version, max_policy_lag);
    if (storage_.agent_size() == 0) break;
    const uint64_t key = storage_.oldest_key();
    SequenceOut seq;
    seq.observations = out->observations.data() + size_t{count} * spec.sequence_length * od;
    seq.actions = out->actions.data() + size_t{count} * n * ad;
    seq.rewards = out->rewards.data() + size_t{count} * n;
    seq.dense_rewards = out->dense_rewards.data() + size_t{count} * n;
    seq.log_probs = out->behaviour_log_probs.data() + size_t{count} * n;
    seq.flags = out->step_flags.data() + size_t{count} * n;
    const size_t len = storage_.ReadSequence(key, n, seq, /*stop_at_chunk_end=*/true);
    out->keys[count] = key;
    out->probabilities[count] = 1.0f;
    out->importance_weights[count] = 1.0f;
    out->lengths[count] = static_cast<uint32_t>(len);
    out->policy_versions[count] = storage_.policy_version(key);
    storage_.PopFront(len);
    ++count;
  }
  out->Truncate(count);
  stats_.total_samples += count;
  ++stats_.batches;
  return Status::kOk;
}

void QueueTable::Close() {
  {
    std::lock_guard lock(mu_);
    closed_ = true;
  }
  cv_.notify_all();
}

TableStats QueueTable::Stats() const {
  std::lock_guard lock(mu_);
  TableStats s = stats_;
  s.size = storage_.size();
  return s;
}

}  // namespace apprentice::replay
