// The `learner` section for the off-policy actor–critic family: DDPGfD, and the DDPG and TD3
// baselines as presets of the same code. `algorithm` picks the defaults; every field can be set.
// The keys, their defaults per algorithm and what they mean are listed in learner/README.md.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/common/config.h"
#include "core/nets/activations.h"
#include "core/shaping/reward_shaping.h"

namespace apprentice::learner::ddpgfd {

struct Td3Settings {
  bool twin_critics = false;  // clipped double-Q: min of two target critics
  float target_noise = 0.0f;  // σ of the target policy smoothing, in units of half the range
  float noise_clip = 0.5f;    // |noise| bound, same units
  int policy_delay = 1;       // actor and target updates every d critic updates
};

struct DdpgfdSettings {
  std::string algorithm = "ddpgfd";
  uint32_t batch_size = 256;
  uint32_t n_step = 10;  // n; the request's sequence_length is n + 1
  float gamma = 0.99f;
  float lambda_n = 1.0f;           // λ1: weight of the n-step loss (ignored when n_step == 1)
  float critic_l2 = 1e-5f;         // λ2: L2 on the critic weights
  float actor_l2 = 0.0f;           // λ2 of the actor (the paper's L_reg^A)
  float lambda_grad = 1.0f;        // λ3: weight of |∇aQ|² in the priority
  float priority_epsilon = 1e-3f;  // ε
  float critic_lr = 1e-3f;
  float actor_lr = 1e-4f;
  float tau = 0.005f;      // Polyak rate of the target networks
  float grad_clip = 0.0f;  // joint gradient-norm clip per network (0: none)
  std::vector<int> critic_hidden{256, 256};
  nets::Activation critic_activation = nets::Activation::kRelu;
  bool use_importance_weights = true;
  std::string table = "prioritized";  // replay table to sample ("prioritized" or "uniform")
  bool send_priorities = true;        // PriorityUpdate after every batch (prioritized table)
  float min_demo_fraction = 0.0f;     // share of each training batch drawn from the demos
  uint64_t pretrain_steps = 0;        // updates on demo-only batches before training
  bool pretrain_actor = false;        // ... also updating the actor (else critic only)
  uint64_t critic_warmup = 0;         // first training updates that step the critic only
  float bc_weight = 0.0f;             // λ_BC of the behaviour-cloning loss on demo samples
  bool q_filter = true;               // BC only where Q(s, a_demo) > Q(s, π(s)) (Nair et al. 2018)
  bool q_filter_twin_min = false;     // with twin critics, the filter compares min(Q1, Q2)
  bool parallel_critics = false;      // with twin critics, the two critics step on two threads
  Td3Settings td3;
  float updates_per_env_step = 0;  // informational: checked against the replay's ratio
  uint64_t publish_every = 50;     // M: publish policy weights every M updates
  double stats_period_s = 1.0;
  uint64_t max_updates = 0;  // stop after this many training updates (0: never)
  uint32_t request_timeout_ms = 1000;
  int prefetch = 2;
  std::string checkpoint_path;       // default <run.dir>/checkpoints/learner.ckpt
  double checkpoint_every_s = 30.0;  // ≤ 0: only on signal, command and exit
  uint64_t seed = 1;
  // POfD shaping r' = w_env·r − λ1·log D_w(s, a) of every sampled step (learner.shaping.*, λ1 over
  // env steps; core/shaping). Off (λ1 = 0) by default for the whole family.
  shaping::ShapingSettings shaping;
  double discriminator_stale_s = 30.0;  // no new discriminator weights for this long: stale
};

// Reads `learner.*` with the defaults of config's `algorithm` (ddpgfd | ddpg | td3).
// Throws Error(kConfig) naming the field on a bad value.
DdpgfdSettings ReadDdpgfdSettings(const Config& config);

}  // namespace apprentice::learner::ddpgfd
