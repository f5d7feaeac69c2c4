// The actor's part of the run config: actor.*, evaluator.*, run.seed (actor i seeds its envs
// with seed·1000003 + i) and the task. Each key is declared (type, default, range, meaning)
// where ReadActorSettings reads it; `apprentice-actor --describe-config` prints them.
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
  // > 0: act exactly this many env steps (rounded up to a multiple of actor.envs) with each
  // policy version, then wait for the next one (see Actor::Run).
  uint64_t lockstep_steps = 0;
  double wait_for_replay_s = 60;
  double stats_period_s = 1;
  int eval_episodes = 5;
  uint64_t eval_seed = 12345;
  uint64_t eval_every_env_steps = 0;   // 0: every new policy version
  std::string learner_id = "learner";  // dds.learner_id: the only sender of weights taken
  uint64_t max_weights_version_jump = 1000000;
  int replay_shards = 1;  // replay.shards: actor i feeds shard i mod replay_shards
};

// Throws Error(kConfig) naming the field on a bad value.
ActorSettings ReadActorSettings(const Config& config);

// Noise σ of actor `index` of `count`: scale · spread^(−index/(count−1)).
double NoiseScaleForActor(double scale, double spread, int index, int count);

}  // namespace apprentice::actor
