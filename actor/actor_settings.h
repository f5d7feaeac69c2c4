// The actor's part of the run config. Fields (defaults in brackets):
//   task.name                    registry name of the task [required]
//   task.*                       the task's own overrides (model_path, sparse_k, ...)
//   run.seed                     [1]; actor i seeds its envs with seed·1000003 + i
//   actor.envs                   environments stepped together, K [8]
//   actor.threads                worker threads stepping them [1]
//   actor.chunk_length           steps per published chunk, T [32]
//   actor.initial                random | initial: how to act before the first weights [random]
//   actor.noise.type             gaussian | ou | none, for deterministic policies [gaussian]
//   actor.noise.scale            σ of actor 0, in units of half the action range [0.1]
//   actor.noise.spread           σ of the last actor = scale / spread (geometric, as Ape-X) [1]
//   actor.noise.ou_theta         [0.15]
//   actor.publish_timeout_s      longest wait on flow control before a chunk is dropped [30]
//   actor.publish_backlog        chunks the writer may hold unacknowledged before it blocks [16]
//   actor.wait_for_replay_s      at start, longest wait for a trajectory reader (replay server)
//                                before the actor gives up with exit 1; 0: start at once [60]
//   actor.stats_period_s         [1]
//   evaluator.episodes           episodes per evaluation round [5]
//   evaluator.seed               seed of evaluation episode j is seed + j [12345]
#pragma once

#include <cstdint>
#include <string>

#include "core/common/config.h"

namespace apprentice::actor {

enum class NoiseType { kNone, kGaussian, kOrnsteinUhlenbeck };
enum class InitialBehaviour { kRandom, kInitialWeights };

struct ActorSettings {
  std::string task;
  Config task_config;
  uint64_t seed = 1;
  int num_envs = 8;
  int threads = 1;
  int chunk_length = 32;
  InitialBehaviour initial = InitialBehaviour::kRandom;
  NoiseType noise = NoiseType::kGaussian;
  double noise_scale = 0.1;
  double noise_spread = 1.0;
  double ou_theta = 0.15;
  double publish_timeout_s = 30;
  int publish_backlog = 16;
  double wait_for_replay_s = 60;
  double stats_period_s = 1;
  int eval_episodes = 5;
  uint64_t eval_seed = 12345;
};

// Throws Error(kConfig) naming the field on a bad value.
ActorSettings ReadActorSettings(const Config& config);

// Noise σ of actor `index` of `count`: scale · spread^(−index/(count−1)).
double NoiseScaleForActor(double scale, double spread, int index, int count);

}  // namespace apprentice::actor
