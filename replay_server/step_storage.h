// Contiguous storage of trajectory steps: demonstrations in a fixed region that is never
// evicted, agent steps in a FIFO ring behind it.
//
// Layout: one column per field (obs, action, reward, dense reward, [behaviour log-prob], flags,
// policy version), each a single allocation of (demo_count + capacity) rows; no per-step heap
// objects. A step's next observation is the following step's observation, except at boundaries
// (episode ends and the last step of every chunk), whose next observations live in a FIFO side
// store of BoundaryRecords. Consecutive chunks of one environment stream are linked through
// their boundary record (successor key), so sequences run across chunk edges but never across
// an episode end.
//
// Keys: demo rows have keys [0, demo_count); agent steps get demo_count, demo_count+1, ... in
// insertion order. An agent key k is live iff oldest_key() ≤ k < next_key(); its slot is
// demo_count + (k - demo_count) % capacity. Slots are what selectors see.
//
// Memory per agent step: 4·(obs_dim + act_dim) + 4 (reward) + 4 (dense) [+ 4 log-prob] + 1 flags
// + 4 policy version, plus obs_dim·4 + 16 per chunk for its last step's next observation.
// Columns are allocated without being touched, so resident memory grows with the fill level.
//
// Thread-safety: const methods only read (the table's samplers call them in parallel, under its
// shared lock); the others need exclusive access.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <unordered_map>
#include <vector>

#include "core/demos/dataset.h"
#include "core/replay/chunk_view.h"
#include "core/replay/step_flags.h"

namespace apprentice::replay {

// The storage's own flag bits, above the wire bits of core/replay/step_flags.h: they are set
// and read only here and are masked off (kWireMask) before a step leaves the server.
namespace step_flags {
inline constexpr uint8_t kBoundary = 8;     // storage holds this step's next observation
inline constexpr uint8_t kDemo = 16;        // a demonstration step
inline constexpr uint8_t kHasLogProb = 32;  // behaviour_log_prob is meaningful
static_assert((kWireMask & (kBoundary | kDemo | kHasLogProb)) == 0);
}  // namespace step_flags

inline constexpr uint64_t kNoKey = ~uint64_t{0};

struct StorageLayout {
  uint32_t obs_dim = 0;
  uint32_t act_dim = 0;
  size_t capacity = 0;           // agent steps kept before FIFO eviction (> 0)
  size_t demo_capacity = 0;      // demonstration rows this storage can hold (fixed)
  bool store_log_probs = false;  // keep behaviour log-probs (on-policy tables need them)
  bool link_chunks = true;       // join consecutive chunks of a stream into one episode
};

// Destination rows of one sampled sequence of up to n transitions (n + 1 observation rows).
// Rows past the sequence's length are left as they were (the caller zero-fills the batch).
struct SequenceOut {
  float* observations;   // (n + 1) × obs_dim
  float* actions;        // n × act_dim
  float* rewards;        // n
  float* dense_rewards;  // n
  float* log_probs;      // n, or nullptr
  uint8_t* flags;        // n, wire flags only
};

struct AppendResult {
  uint64_t first_key = kNoKey;  // keys [first_key, first_key + count)
  size_t count = 0;
  size_t evicted = 0;              // agent steps evicted to make room
  bool linked = false;             // continued the stream's previous chunk
  uint64_t linked_owner = kNoKey;  // when linked: the boundary step whose successor was set
};

// A copy of live contents in key order, for checkpoints (taken under the table lock): everything,
// or (incremental checkpoints) the agent rows from some key on, with or without the demo region.
struct StorageSnapshot {
  StorageLayout layout;
  uint64_t demo_count = 0;
  uint64_t oldest_key = 0;
  uint64_t next_key = 0;
  std::vector<float> observations, actions, rewards, dense_rewards, log_probs;
  std::vector<uint8_t> flags;
  std::vector<uint32_t> policy_versions;
  // Boundary records in key order (demo ones first).
  std::vector<uint64_t> boundary_owner, boundary_successor;
  std::vector<float> boundary_next_obs;
  struct Stream {
    std::string id;
    uint64_t episode_id;
    uint64_t last_key;
  };
  std::vector<Stream> streams;
};

class StepStorage {
 public:
  explicit StepStorage(const StorageLayout& layout);

  const StorageLayout& layout() const { return layout_; }
  uint64_t demo_count() const { return demo_count_; }
  uint64_t oldest_key() const { return oldest_key_; }
  uint64_t next_key() const { return next_key_; }
  size_t agent_size() const { return static_cast<size_t>(next_key_ - oldest_key_); }
  size_t size() const { return static_cast<size_t>(demo_count_) + agent_size(); }
  size_t num_slots() const { return layout_.demo_capacity + layout_.capacity; }
  bool full() const { return agent_size() == layout_.capacity; }

  bool Contains(uint64_t key) const {
    return key < demo_count_ || (key >= oldest_key_ && key < next_key_);
  }
  bool IsDemoKey(uint64_t key) const { return key < demo_count_; }
  size_t SlotOf(uint64_t key) const;
  uint64_t KeyOfSlot(size_t slot) const;  // requires a live slot

  // Loads demonstration episodes into the demo region. Only before any agent step, and only once;
  // data.size() ≤ demo_capacity; dims must match (Error(kInvalidArgument) otherwise).
  void LoadDemos(const demos::DemoDataset& data);

  // Appends a chunk that ValidateChunk accepted. Evicts the oldest agent steps when the ring is
  // full (so count ≤ capacity is required). O(steps × row width).
  AppendResult Append(const ChunkView& chunk);

  // Copies the sequence that starts at live key `key`, following the episode for up to
  // `max_transitions` steps; stops after a terminated or truncated step, or where the stored
  // trajectory ends (newest data, or a chunk whose successor was never linked). Returns the
  // number of transitions written (≥ 1); observation rows 0..length are written.
  size_t ReadSequence(uint64_t key, size_t max_transitions, const SequenceOut& out) const;

  uint8_t flags(uint64_t key) const { return flags_[SlotOf(key)]; }
  uint32_t policy_version(uint64_t key) const { return versions_[SlotOf(key)]; }
  std::span<const float> observation(uint64_t key) const;
  std::span<const float> action(uint64_t key) const;
  float reward(uint64_t key) const { return rewards_[SlotOf(key)]; }
  // The stored next observation of a boundary step; empty span when the step is no boundary.
  std::span<const float> boundary_next_observation(uint64_t key) const;

  StorageSnapshot Snapshot() const { return SnapshotFrom(oldest_key_, /*with_demos=*/true); }
  // The agent rows [max(from_key, oldest_key()), next_key()) with their boundary records, and the
  // demo rows when with_demos. Key counters and streams are always the current ones.
  StorageSnapshot SnapshotFrom(uint64_t from_key, bool with_demos) const;
  // Replaces the contents. The snapshot's layout must have the same dims; capacity may differ
  // from this storage's as long as the live agent steps fit. Error(kCorrupt) when the snapshot
  // is inconsistent (it came from a file).
  void Restore(const StorageSnapshot& snapshot);

  // Bytes of column storage per slot (the fixed part of the memory cost).
  static size_t BytesPerSlot(const StorageLayout& layout);

 private:
  // FIFO store of boundary records, sorted by owner key. Growable ring.
  class BoundaryStore {
   public:
    explicit BoundaryStore(uint32_t obs_dim) : obs_dim_(obs_dim) {}
    void Push(uint64_t owner, const float* next_obs);
    void PopOwnersBelow(uint64_t key);  // drops records whose owner < key
    // Index of the record of `owner`, or -1. O(log size).
    long Find(uint64_t owner) const;
    // Index of the first record whose owner is >= `owner` (size() if none). O(log size).
    size_t LowerBound(uint64_t owner) const;
    uint64_t owner(size_t i) const { return owner_[Pos(i)]; }
    uint64_t successor(size_t i) const { return successor_[Pos(i)]; }
    void set_successor(size_t i, uint64_t key) { successor_[Pos(i)] = key; }
    const float* next_obs(size_t i) const { return obs_.data() + Pos(i) * obs_dim_; }
    size_t size() const { return size_; }
    void Clear() { head_ = size_ = 0; }

   private:
    size_t Pos(size_t i) const { return (head_ + i) % cap_; }
    void Grow();
    uint32_t obs_dim_;
    size_t head_ = 0, size_ = 0, cap_ = 0;
    std::vector<uint64_t> owner_, successor_;
    std::vector<float> obs_;
  };
  struct StreamState {
    uint64_t episode_id;
    uint64_t last_key;
  };

  void WriteStep(uint64_t key, const float* obs, const float* act, float reward, float dense,
                 const float* log_prob, uint8_t flags, uint64_t version);
  const BoundaryStore& BoundariesFor(uint64_t key) const {
    return IsDemoKey(key) ? demo_boundaries_ : boundaries_;
  }
  void EvictOldest(size_t count);

  StorageLayout layout_;
  uint64_t demo_count_ = 0;
  uint64_t oldest_key_ = 0;  // == demo_count_ when there are no agent steps
  uint64_t next_key_ = 0;
  bool demos_loaded_ = false;

  std::unique_ptr<float[]> obs_, act_, rewards_, dense_, log_probs_;
  std::unique_ptr<uint8_t[]> flags_;
  std::unique_ptr<uint32_t[]> versions_;
  BoundaryStore demo_boundaries_;
  BoundaryStore boundaries_;
  std::unordered_map<std::string, StreamState> streams_;
};

}  // namespace apprentice::replay
