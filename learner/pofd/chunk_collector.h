// The on-policy learner's intake of trajectory chunks, straight from the trajectory topic: a
// background thread takes every chunk as it arrives (so actors never stall on flow control while
// the learner computes), validates it and keeps an owned copy in a bounded FIFO (oldest dropped
// and counted at capacity). The training thread then fills a batch with Fill(): chunks whose
// behaviour version is older than current − max_lag are dropped and counted as stale, evaluation
// chunks are ignored.
// This is the one FIFO and staleness filter of on-policy data: the replay server has no queue
// table, since an on-policy batch is used once and the filter needs the learner's current version
// when the batch is formed (learner/pofd/README.md).
// Thread-safety: Fill(), counters() and Close() from one consumer thread; the background thread
// owns the DDS reader.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "core/dds/node.h"
#include "core/dds/validation.h"
#include "learner/pofd/rollout.h"

namespace apprentice::learner::pofd {

struct OwnedChunk {
  std::string stream;
  uint32_t env_index = 0;
  uint64_t episode_id = 0, policy_version = 0;
  uint32_t obs_dim = 0, act_dim = 0;
  bool evaluation = false;
  int steps = 0;
  std::vector<float> obs, act, rew, dense, logp, boundary_next;
  std::vector<uint8_t> flags;
  std::vector<uint32_t> boundaries;
  replay::ChunkView View() const;  // points into this chunk
};

struct CollectorCounters {
  uint64_t received = 0, stale_chunks = 0, stale_steps = 0, overflow_chunks = 0, ignored_chunks = 0;
  uint64_t rejected = 0, accepted_steps = 0;
};

class ChunkCollector {
 public:
  ChunkCollector(dds::Node& node, int obs_dim, int act_dim, size_t capacity_steps,
                 dds::RejectCounters* rejects);
  ~ChunkCollector();
  ChunkCollector(const ChunkCollector&) = delete;
  ChunkCollector& operator=(const ChunkCollector&) = delete;

  // Appends chunks of versions ≥ min_version to batch until it holds ≥ steps steps or the timeout
  // passes. True when the batch is full.
  bool Fill(RolloutBatch& batch, size_t steps, uint64_t min_version,
            std::chrono::milliseconds timeout);
  // Drops every buffered chunk older than min_version (counted stale).
  void DropOlderThan(uint64_t min_version);
  void Close();
  CollectorCounters counters() const;

 private:
  void Loop();
  bool Stale(const OwnedChunk& c, uint64_t min_version);

  dds::Node& node_;
  int obs_dim_, act_dim_;
  size_t capacity_steps_;
  dds::RejectCounters* rejects_;
  mutable std::mutex mu_;
  std::condition_variable cv_;
  std::deque<OwnedChunk> queue_;
  size_t queued_steps_ = 0;
  CollectorCounters counters_;
  std::atomic<bool> closed_{false};
  std::thread thread_;
};

}  // namespace apprentice::learner::pofd
