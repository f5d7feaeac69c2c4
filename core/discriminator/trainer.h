// The discriminator's training, without DDS (the server, the learner's local mode and the tests
// share it). POfD's D_w step (Kang et al. 2018, Algorithm 1): expert pairs from the
// demonstrations labelled 1, policy pairs from a window of recent trajectories labelled 0,
//   L = mean_E softplus(−l) + mean_π softplus(l) − β · mean H(σ(l)) (+ Adam weight decay),
// all in logit space (nets::DiscriminatorLoss), on inputs normalised by a running normaliser of
// [s; a] (updated with the demonstrations once and with every policy step added).
// The window is a ring buffer of the newest window_steps policy pairs; minibatches are drawn
// uniformly from it and from the demonstrations.
// Not thread-safe.
#pragma once

#include <cstdint>
#include <random>
#include <span>
#include <string>

#include "core/common/config.h"
#include "core/demos/dataset.h"
#include "core/discriminator/settings.h"
#include "core/nets/optimiser.h"
#include "core/shaping/discriminator_model.h"

namespace apprentice::discriminator {

struct TrainReport {
  uint64_t updates = 0;        // updates in this call
  double loss = 0;             // mean over the updates (cross-entropy part)
  double entropy = 0;          // mean Bernoulli entropy of D over the batches
  double expert_accuracy = 0;  // share of expert pairs with l > 0, over the batches
  double policy_accuracy = 0;  // share of policy pairs with l < 0
  double grad_norm = 0;
};

struct TrainerState;  // for checkpoints (trainer.cc)

class DiscriminatorTrainer {
 public:
  DiscriminatorTrainer(const DiscriminatorSettings& settings, const envs::EnvSpec& env,
                       const demos::DemoDataset& expert);

  // Adds T policy steps (obs: T × obs_dim row-major, act: T × act_dim, rewards: T) to the window.
  void AddPolicySteps(std::span<const float> obs, std::span<const float> act,
                      std::span<const float> rewards, int steps);
  // `updates` minibatch steps (needs a non-empty window). Throws Error(kInvalidArgument) if empty.
  TrainReport Train(int updates);

  // Mean of w_env·r + λ1·(−log D_w) and of −log D_w over the newest `steps` window entries.
  struct RewardReport {
    double mean_shaped_reward = 0, mean_bonus = 0, mean_expert_bonus = 0;
  };
  RewardReport Rewards(const shaping::ShapingTerms& terms, int steps);

  shaping::DiscriminatorModel& model() { return model_; }
  const shaping::DiscriminatorModel& model() const { return model_; }
  size_t window_size() const { return window_filled_; }
  uint64_t policy_steps_added() const { return added_; }
  uint64_t updates() const { return updates_; }
  size_t expert_pairs() const { return static_cast<size_t>(expert_.cols()); }

  // Network, optimiser, normaliser and counters (not the window) as a byte payload.
  std::string SaveState() const;
  // Throws Error(kCorrupt) for a damaged payload, Error(kLayoutMismatch) for another network.
  void LoadState(std::string_view payload, const std::string& source);

 private:
  void Sample(const nets::Matrix& from, size_t available, int count, nets::Matrix& out, int offset);

  DiscriminatorSettings settings_;
  shaping::DiscriminatorModel model_;
  nets::Adam adam_;
  nets::Matrix expert_;  // prepared expert inputs, input_dim × N_E
  nets::Matrix window_;  // prepared policy inputs, input_dim × window_steps (ring)
  std::vector<float> window_rewards_;
  size_t window_next_ = 0, window_filled_ = 0;
  uint64_t added_ = 0, updates_ = 0;
  std::mt19937_64 rng_;
  nets::Matrix batch_, step_in_, step_act_;
  nets::RowVector d_logits_, d_expert_, d_agent_;
};

}  // namespace apprentice::discriminator
