// The actor process's logic: K environments stepped together with one batched policy forward
// pass per step, exploration noise, chunks of T steps published on the trajectory topic,
// episode results and stats, and the newest policy weights picked up between steps.
//
// Per step: poll control and weights (non-blocking) → act (random until the first weights,
// if so configured) → noise → BatchedEnv::Step → record each env's step; publish every full
// chunk. When new weights arrive, partial chunks are published first, so every chunk's
// policy_version is the one that produced all of its steps. Flow control: a chunk whose write
// blocks is retried until actor.publish_timeout_s, then dropped and counted.
#pragma once

#include <cstdint>
#include <memory>
#include <random>
#include <vector>

#include "actor/actor_settings.h"
#include "actor/chunk_assembler.h"
#include "actor/exploration.h"
#include "actor/weights_follower.h"
#include "core/common/config.h"
#include "core/dds/node.h"
#include "core/dds/writer.h"
#include "core/envs/batched_env.h"
#include "core/policy/acting_policy.h"
#include "core/runtime/control_listener.h"
#include "core/runtime/rate_meter.h"

namespace apprentice::actor {

struct ActorIdentity {
  int index = 0;  // this actor's number among the run's actors (spreads the noise scale)
  int count = 1;
};

struct ActorCounters {
  uint64_t env_steps = 0, episodes = 0, chunks_published = 0, chunks_dropped = 0;
  double publish_wait_s = 0;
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
  uint64_t lockstep_steps_done_ = 0;  // env steps acted with the current version (lockstep mode)
  runtime::RateMeter step_rate_;
  runtime::Ticker stats_ticker_;
  bool paused_ = false, stop_ = false;
};

}  // namespace apprentice::actor
