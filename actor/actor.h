// The actor process's logic: K environments stepped together with one batched policy forward
// pass per step, exploration noise, chunks of T steps published on the trajectory topic,
// episode results and stats, and the newest policy weights picked up between steps.
//
// Per step: poll control and weights (non-blocking) → act (random until the first weights,
// if so configured) → noise → BatchedEnv::Step → record each env's step; publish every full
// chunk. When new weights arrive, partial chunks are published first, so every chunk's
// policy_version is the one that produced all of its steps.
//
// Delivery and backpressure: a chunk counts as published only once the replay server's reader
// acknowledged it (reliable DDS acknowledgements); until then it is in flight. Before each step
// the actor settles acknowledgements; while actor.publish_backlog chunks are in flight, or no
// replay server is matched at all, it stops stepping and waits (polling control, publishing
// stats; the time is ActorStats extra blocked_s). Chunks in flight when the server's reader goes
// away (its DDS lease expired: stopped or dead for longer than the lease, 10 s by default) are
// lost and counted as dropped; so are chunks still unacknowledged after actor.publish_timeout_s
// of waiting, and a chunk whose write blocked that long. Every drop is logged as an error.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "actor/actor_settings.h"
#include "actor/chunk_assembler.h"
#include "actor/exploration.h"
#include "actor/weights_follower.h"
#include "core/common/config.h"
#include "core/common/persistent_counters.h"
#include "core/dds/node.h"
#include "core/dds/reject_log.h"
#include "core/dds/writer.h"
#include "core/envs/batched_env.h"
#include "core/policy/acting_policy.h"
#include "core/runtime/control_listener.h"
#include "core/runtime/rate_meter.h"

namespace apprentice::actor {

struct ActorIdentity {
  int index = 0;  // this actor's number among the run's actors (spreads the noise scale)
  int count = 1;
  // Where the step counters are kept so that they outlive the process ("": nowhere), and whether
  // to go on counting from what that file holds (a restarted actor of the same run).
  std::string counters_path;
  bool resume_counters = false;
};

struct ActorCounters {
  uint64_t env_steps = 0, episodes = 0;
  uint64_t chunks_written = 0;    // handed to DDS
  uint64_t chunks_published = 0;  // acknowledged by the replay server's reader
  uint64_t chunks_in_flight = 0;  // written, not acknowledged yet
  uint64_t chunks_dropped = 0;    // never acknowledged and given up (see the file comment)
  uint64_t steps_published = 0;   // env steps in acknowledged chunks
  uint64_t steps_in_flight = 0;
  uint64_t steps_dropped = 0;
  double publish_wait_s = 0;  // inside blocked writes
  double blocked_s = 0;       // not stepping: backlog full or no replay server
};

// Not thread-safe: one thread calls Run().
class Actor {
 public:
  Actor(dds::Node& node, const Config& config, ActorIdentity identity);
  // Steps until SIGINT/SIGTERM, a STOP command, or max_env_steps (> 0). Publishes partial
  // chunks and final stats before returning.
  void Run(uint64_t max_env_steps = 0);
  const ActorCounters& counters() const { return counters_; }
  uint64_t policy_version() const { return weights_.version(); }

 private:
  // Chunks written before a replay server's reader matched would be lost while their steps
  // count: wait for one (actor.wait_for_replay_s; Error(kTimeout) when none comes).
  void WaitForChunkReader();
  void PublishChunk(int env);
  // Moves the chunks the replay server acknowledged from in flight to published (waiting at
  // most `wait` for acknowledgements); chunks in flight when a reader went away are dropped.
  // Returns the number of matched chunk readers.
  int SettleDelivery(std::chrono::milliseconds wait);
  // Backpressure: returns when fewer than actor.publish_backlog chunks are in flight and a
  // replay server is matched (or none is required), or when stopping.
  void AwaitDelivery();
  void Drop(uint64_t chunks, const char* why);  // counts and logs (loudly)
  void DropInFlight(const char* why);
  void PublishAllPartial();
  void PublishEpisode(int env, const envs::StepResult& last);
  void PublishStats(bool final);
  bool ShouldStop();

  dds::Node& node_;
  ActorSettings settings_;
  ActorIdentity identity_;
  envs::BatchedEnv envs_;
  policy::ActingPolicy policy_;
  dds::RejectCounters rejects_;
  dds::RejectLog reject_log_{"samples"};
  WeightsFollower weights_;
  runtime::ControlListener control_;
  dds::Writer<dds::TrajectoryChunk> chunk_writer_;
  dds::Writer<dds::EpisodeResult> episode_writer_;
  dds::Writer<dds::ActorStats> stats_writer_;
  ChunkAssembler assembler_;
  ExplorationNoise noise_;
  std::mt19937_64 rng_;
  std::vector<float> obs_before_, actions_, log_probs_;
  std::vector<bool> first_;
  std::vector<double> episode_dense_, episode_sparse_;
  std::vector<int> episode_length_;
  double stats_dense_sum_ = 0, stats_sparse_sum_ = 0;
  uint64_t stats_episodes_ = 0;
  ActorCounters counters_;
  // counters_ mirrored into identity_.counters_path (core/common/persistent_counters.h).
  std::unique_ptr<PersistentCounters> saved_counters_;
  bool counters_resumed_ = false;
  void SaveCounters();
  uint64_t lockstep_steps_done_ = 0;  // env steps acted with the current version (lockstep mode)
  runtime::RateMeter step_rate_;
  runtime::Ticker stats_ticker_;
  bool paused_ = false, stop_ = false;
  // With actor.wait_for_replay_s 0 (benchmarks) the actor steps without a replay server.
  bool require_reader_ = true;
  int32_t matched_current_ = 0;  // the chunk writer's publication-matched counts, last seen
  uint32_t matched_total_ = 0;
  std::chrono::steady_clock::time_point last_drop_log_{};
  std::optional<std::chrono::steady_clock::time_point> blocked_since_;  // while in AwaitDelivery
};

}  // namespace apprentice::actor
