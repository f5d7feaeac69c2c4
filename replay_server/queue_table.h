// FIFO queue of trajectory steps for on-policy learners (PPO/TRPO under POfD): every step is
// served once, oldest first, as sequences that end at episode ends and at chunk ends (never
// following a chunk link, so consumption stays strictly FIFO). Steps whose behaviour policy is
// more than max_policy_lag versions behind the learner's current version are dropped and
// counted (stale_dropped). At capacity the oldest steps are dropped (counted in evicted), so
// actors never block on a slow on-policy learner.
//
// Sample replies: probabilities and importance weights are 1 (no prioritisation); the reply may
// hold fewer than batch_size sequences (batch_size tells how many); sequences without an end
// flag on their last step bootstrap from observation row lengths[b] (GAE at a chunk edge).
//
// Thread-safety: all public methods are thread-safe (one mutex). Sample waits at most
// spec.timeout for fresh steps; Close() wakes waiters with kClosed.
#pragma once

#include <condition_variable>
#include <memory>
#include <mutex>

#include "replay_server/table.h"

namespace apprentice::replay {

struct QueueOptions {
  std::string name = "queue";
  uint32_t obs_dim = 0;
  uint32_t act_dim = 0;
  size_t capacity = 65'536;
  uint32_t max_chunk_steps = 1000;
  uint32_t max_batch_size = 4096;
  uint32_t max_sequence_length = 1025;
  bool accept_evaluation_chunks = false;
};

class QueueTable {
 public:
  explicit QueueTable(QueueOptions options);
  ~QueueTable();
  QueueTable(const QueueTable&) = delete;
  QueueTable& operator=(const QueueTable&) = delete;

  // Never waits: validates and appends (dropping the oldest steps at capacity).
  InsertResult Insert(const ChunkView& chunk);
  // Pops up to spec.batch_size sequences of steps whose policy version v satisfies
  // v + max_policy_lag ≥ policy_version. kNotReady when none arrived within spec.timeout.
  // min_demo_fraction must be 0 (a queue holds no demonstrations).
  Status Sample(const SampleSpec& spec, uint64_t policy_version, uint32_t max_policy_lag,
                SampleBatch* out, std::string* message = nullptr);
  void Close();
  TableStats Stats() const;
  const QueueOptions& options() const { return options_; }

 private:
  void DropStaleLocked(uint64_t policy_version, uint32_t max_policy_lag);

  QueueOptions options_;
  mutable std::mutex mu_;
  std::condition_variable cv_;
  bool closed_ = false;
  StepStorage storage_;
  TableStats stats_;
};

}  // namespace apprentice::replay
