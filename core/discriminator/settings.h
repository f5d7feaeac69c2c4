// The discriminator server's part of the run config (discriminator_server/README.md lists every
// key with its default). Network shape keys (discriminator.hidden, .activation) are read by
// core/shaping's ReadDiscriminatorSpec so learners build the same network.
#pragma once

#include <cstdint>
#include <string>

#include "core/common/config.h"
#include "core/nets/discriminator.h"
#include "core/shaping/reward_shaping.h"

namespace apprentice::discriminator {

struct DiscriminatorSettings {
  std::string task;
  Config task_config;
  std::string demos_path;  // demos.path, or discriminator.demos
  int demo_episodes = 0;   // use only the first N episodes of the file (0: all)
  float learning_rate = 3e-4f;
  float weight_decay = 0.0f;     // coupled L2 in Adam
  float entropy_weight = 1e-3f;  // bonus on the Bernoulli entropy of D (GAIL's entcoeff)
  float grad_clip = 10.0f;       // gradient-norm clip per update (0: off)
  int batch_size = 256;          // expert pairs and policy pairs per update (each)
  int window_steps = 10000;      // ring buffer of the newest policy pairs
  int round_steps = 1000;        // new policy steps between two training rounds
  int updates_per_round = 10;
  int min_policy_steps = 1000;  // no training before the window holds this many
  bool normalise_input = true;
  bool use_evaluation_chunks = false;
  uint64_t min_policy_version = 1;  // chunks of older behaviour versions (random warm-up) ignored
  double stats_period_s = 1.0;
  std::string checkpoint_path;  // "" turns checkpoints off
  double checkpoint_every_s = 30;  // small (the discriminator's weights): cheap to write often
  uint64_t max_updates = 0;  // stop after this many updates (0: never)
  uint64_t seed = 1;
  nets::DiscriminatorSpec spec;
  shaping::ShapingSettings shaping;  // the learner's λ1 / w_env, for mean_shaped_reward
};

// Throws Error(kConfig) naming the field.
DiscriminatorSettings ReadDiscriminatorSettings(const Config& config);

}  // namespace apprentice::discriminator
