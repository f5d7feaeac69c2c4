// A replay table: step storage (demos + FIFO ring of agent steps), a selector (prioritized or
// uniform), a rate limiter and the β schedule, behind one mutex.
//
// Priorities: the learner sends p = δ² + λ3|∇aQ|² + ε per sampled key; the table adds ε_D
// (demo_bonus) for demonstration keys and the selector applies ^α. New agent steps get the
// largest raw priority seen so far (initially initial_priority), demos that plus ε_D.
// Importance weights: w_i = (N·P(i))^−β / max_j (N·P(j))^−β = (P(i) / P_min)^−β, with P_min from
// the min-tree; with a minimum demo fraction f the batch is a mixture (⌈f·B⌉ draws from the
// demos, the rest from the whole table) and P is the mixture's per-draw probability.
//
// Thread-safety: every public method is thread-safe, and samples are served in parallel with
// each other. Two locks, always taken in this order:
//   mu_       the control state: rate limiter, stats, β's batch count, the sampling seed stream,
//             closed_, change tracking; Insert/Sample wait on cv_ under it (always with a
//             timeout; Close() wakes every waiter with kClosed);
//   data_mu_  (reader-writer) the rows and the selector: Insert, UpdatePriorities and Restore
//             change them holding mu_ and data_mu_ exclusively; Sample, Checkpoint and Changes
//             take data_mu_ shared while still holding mu_, then let mu_ go, so that they copy
//             rows in parallel with each other and with admissions, stats and rate-limiter
//             bookkeeping, and never see a half-done insert.
// So data is changed only under both locks and read under either; a writer waiting for the
// exclusive lock holds mu_, so no new reader overtakes it (inserts wait for at most the copies
// already running). Checkpoint() and Changes() hold data_mu_ only for a copy of the live
// contents (memcpy speed, ~10 ms per 10^6 Hopper steps) or of what changed.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <random>
#include <shared_mutex>
#include <span>
#include <string>

#include "core/demos/dataset.h"
#include "core/replay/chunk_validation.h"
#include "core/replay/sample_batch.h"
#include "replay_server/beta_schedule.h"
#include "replay_server/rate_limiter.h"
#include "replay_server/selector.h"
#include "replay_server/step_storage.h"
#include "replay_server/table_stats.h"

namespace apprentice::replay {

struct TableOptions {
  std::string name = "prioritized";
  std::string selector = "prioritized";  // "prioritized" or "uniform"
  uint32_t obs_dim = 0;
  uint32_t act_dim = 0;
  size_t capacity = 1'000'000;  // agent steps
  double alpha = 0.6;
  double beta0 = 0.4;
  uint64_t beta_anneal_batches = 100'000;
  double initial_priority = 1.0;
  // Largest raw priority an update may set: larger (and non-finite or negative) ones are counted
  // as invalid and dropped, so one bad or forged update cannot take over sampling.
  double max_priority = 1e6;
  double demo_bonus = 1.0;  // ε_D
  uint32_t max_chunk_steps = 1000;
  uint32_t max_batch_size = 1024;
  uint32_t max_sequence_length = 64;  // n + 1 rows
  bool accept_evaluation_chunks = false;
  bool store_log_probs = false;
  RateLimiterOptions rate_limiter;  // max_insert_steps/max_sample_batch/capacity are filled in
  uint64_t seed = 1;
};

enum class Status { kOk, kNotReady, kBadRequest, kClosed, kRejected };
const char* StatusName(Status status);

// Throws Error(kInvalidArgument), the table named (replay.tables.<name>), for options a Table
// would refuse, the rate limiter's bounds included: what the server's --plan checks, so that a
// launch stops before anything starts.
void CheckTableOptions(const TableOptions& options);

struct InsertResult {
  Status status = Status::kOk;
  RejectReason reason = RejectReason::kCount;  // when kRejected
  std::string message;
  uint64_t first_key = kNoKey;
  size_t count = 0;
};

struct SampleSpec {
  uint32_t batch_size = 256;
  uint32_t sequence_length = 2;  // n + 1
  float min_demo_fraction = 0.0f;
  std::chrono::milliseconds timeout{1000};
};

struct UpdateResult {
  size_t applied = 0;
  size_t evicted = 0;  // keys no longer held: ignored
  size_t invalid = 0;  // never-issued keys, non-finite or negative priorities
};

// Everything a checkpoint holds of one table (copied under the lock, written outside it).
struct TableState {
  TableOptions options;
  StorageSnapshot storage;
  std::vector<float> weights;  // selection weight per live step, in storage snapshot order
  double max_priority = 1.0;
  uint64_t limiter_inserts = 0, limiter_samples = 0, limiter_deletes = 0;
  TableStats stats;
};

// What a table changed since its previous Changes() call, for incremental checkpoints: the agent
// rows added since then, the selection weights of older rows that priority updates changed, and
// the chunk links set on older rows. Its cost follows the work done since the last call, not the
// capacity (a full one copies everything, as Checkpoint() does).
struct TableChanges {
  bool full = false;
  TableState head;         // options, key counters, streams, limiter counts, stats;
                           // head.storage holds the new agent rows (no demos), head.weights
                           // one weight per such row
  uint64_t first_key = 0;  // key of head.storage's first agent row
  StorageSnapshot demos;   // full only: the demo region (no agent rows)
  std::vector<float> demo_weights;     // always: every demo row's weight (demos are never evicted)
  std::vector<uint64_t> updated_keys;  // older live agent rows whose weight changed ...
  std::vector<float> updated_weights;  // ... and their weights now
  std::vector<uint64_t> link_owners, link_successors;  // boundary successors set on older rows
};

class Table {
 public:
  // demos: loaded into the never-evicted demo region (may be null). Error(kInvalidArgument) for
  // impossible options (including rate-limiter bounds that could deadlock).
  explicit Table(TableOptions options, const demos::DemoDataset* demos = nullptr);
  ~Table();
  Table(const Table&) = delete;
  Table& operator=(const Table&) = delete;

  // Validates, waits up to `timeout` for the rate limiter, stores. A malformed chunk is rejected
  // and counted under its reason; a timeout is a kRejected/kRateLimited result.
  InsertResult Insert(const ChunkView& chunk, std::chrono::milliseconds timeout);

  // Fills *out with spec.batch_size sequences. kNotReady when the rate limiter (or an empty
  // table) does not admit the batch within spec.timeout; kBadRequest for impossible specs.
  Status Sample(const SampleSpec& spec, SampleBatch* out, std::string* message = nullptr);

  // Bulk update by key (learner priorities without ε_D). O(k log n).
  UpdateResult UpdatePriorities(std::span<const uint64_t> keys, std::span<const float> priorities);

  // Test hook: called by Sample() while it holds the shared data lock (null: none). Set it before
  // sampling starts.
  void SetSampleHookForTesting(std::function<void()> hook) { sample_hook_ = std::move(hook); }

  // Wakes and fails every waiter; later calls return kClosed. Idempotent.
  void Close();

  TableStats Stats() const;
  // The rate limiter's own counts (agent steps admitted, sequences sampled under it), for the
  // peer shards of a sharded run; SetPeerCounts() takes the sums of the peers' and wakes the
  // waiters, since the run-wide diff changed (rate_limiter.h, "Shards").
  struct LimiterCounts {
    uint64_t inserts = 0, samples = 0;
    uint32_t waiting_inserts = 0;  // own only: inserts waiting on the rate limiter now
  };
  LimiterCounts OwnLimiterCounts() const;
  // defer_inserts: hold inserts past the fill-up back even where the diff has room, while a
  // slower peer's inserts wait (shard_fairness.h). peers_known: every peer has been heard (or
  // its grace period is over), so admissions past the fill-up may start.
  void SetPeerCounts(LimiterCounts peers, bool defer_inserts = false, bool peers_known = true);
  // Counts steps that a previous server process took in after its last checkpoint (it died):
  // they are gone, and the counts say so (core/common/persistent_counters.h).
  void AddLostToRestarts(uint64_t steps);
  const TableOptions& options() const { return options_; }
  TableState Checkpoint() const;
  // Everything when `full` or on the first call, else what changed since the previous call. The
  // first call turns on change tracking (one byte per slot).
  TableChanges Changes(bool full);
  // Replaces the contents with a checkpoint's. The checkpoint's dims must match; its capacity
  // may be smaller or equal. Error(kLayoutMismatch/kInvalidArgument/kCorrupt) otherwise.
  void Restore(const TableState& state);

 private:
  std::unique_ptr<Selector> MakeSelector(size_t slots) const;
  double PriorityFor(uint64_t key, double raw) const;
  TableStats StatsLocked() const;

  TableOptions options_;
  BetaSchedule beta_;
  mutable std::mutex mu_;  // see "Thread-safety" above
  std::condition_variable cv_;
  mutable std::shared_mutex data_mu_;
  bool closed_ = false;
  std::unique_ptr<StepStorage> storage_;
  std::unique_ptr<Selector> selector_;
  RateLimiter limiter_;
  uint32_t waiting_inserts_ = 0;  // Insert calls waiting on the limiter (under mu_)
  bool defer_inserts_ = false;    // SetPeerCounts
  std::mt19937_64 rng_;           // seeds one generator per batch (batches are drawn in parallel)
  double max_priority_;
  TableStats stats_;
  // Change tracking for Changes(), on after its first call.
  bool tracking_ = false;
  uint64_t changes_from_ = 0;   // agent rows from this key on are new since the last call
  std::vector<uint8_t> dirty_;  // per slot: weight changed since the last call
  std::vector<size_t> dirty_slots_;
  std::vector<uint64_t> link_owners_, link_successors_;
  std::function<void()> sample_hook_;
};

}  // namespace apprentice::replay
