// The on-policy learners' networks and updates, without DDS: a Gaussian policy built exactly as
// the actors build it (core/policy), a value function, the running observation normaliser that
// travels with the weights, and one update per algorithm:
//   PPO   clipped surrogate on the behaviour log-probs of the batch, entropy weight λ2, several
//         epochs of minibatches (Adam, gradient-norm clip);
//   TRPO  natural gradient of the surrogate (+ λ2·H) by conjugate gradient on exact
//         Fisher-vector products, step scaled to the KL radius max_kl, then a backtracking line
//         search that accepts the first step with mean KL(π_old ‖ π) ≤ max_kl and a positive
//         improvement of at least accept_ratio of the linear prediction (else no step);
//   value V fitted to the GAE λ-returns by minibatch MSE (PPO and TRPO alike);
//   BC    maximum likelihood of the demonstrations' actions under the policy.
// The normaliser is frozen during an update (the batch was acted on with it) and merged with the
// batch's observations only afterwards (ObserveBatch), so behaviour log-probs stay comparable.
// Not thread-safe.
#pragma once

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "core/demos/dataset.h"
#include "core/nets/critic.h"
#include "core/nets/gaussian_policy.h"
#include "core/nets/normaliser.h"
#include "core/nets/optimiser.h"
#include "core/policy/policy_config.h"
#include "learner/checkpoint_file.h"
#include "learner/pofd/rollout.h"
#include "learner/pofd/settings.h"

namespace apprentice::learner::pofd {

struct UpdateReport {
  double policy_loss = 0;  // PPO: clipped surrogate loss; TRPO: −surrogate after the step; BC: NLL
  double value_loss = 0;   // mean (V − R)² of the last value epoch
  double entropy = 0;      // mean policy entropy on the batch (before the step)
  double approx_kl = 0;    // PPO: mean (r − 1) − log r of the last epoch
  double kl = 0;           // TRPO: mean KL(π_old ‖ π_new) of the accepted step (0 when none)
  double clip_fraction = 0;
  double grad_norm = 0;
  double mean_return = 0, mean_advantage = 0, advantage_std = 0, explained_variance = 0;
  double expected_improvement = 0, improvement = 0;  // TRPO line search
  int line_search_steps = 0;
  bool step_accepted = true;
  int epochs = 0;
  bool finite = true;
};

class OnPolicyAgent {
 public:
  OnPolicyAgent(const OnPolicySettings& settings, const policy::PolicyConfig& policy_config,
                uint64_t seed);

  // One PPO or TRPO update on batch (training_rewards() already shaped).
  UpdateReport Update(const RolloutBatch& batch);
  // `updates` BC minibatch steps on the demonstrations given to SetDemonstrations.
  UpdateReport BcUpdate(int updates);
  // BC data; with normalisation on, the normaliser is fitted to the demonstrations' observations.
  void SetDemonstrations(const demos::DemoDataset& demos);
  // Merges the batch's observations into the normaliser (call after Update).
  void ObserveBatch(const RolloutBatch& batch);

  nets::GaussianPolicy& policy() { return policy_; }
  const nets::GaussianPolicy& policy() const { return policy_; }
  nets::ValueFunction& value() { return value_; }
  bool normalises() const { return normalise_; }
  const nets::RunningNormaliser& normaliser() const { return normaliser_; }
  const policy::PolicyConfig& policy_config() const { return policy_config_; }
  uint64_t updates() const { return updates_; }

  // Networks, optimisers, normaliser and update count as learner checkpoint records named
  // "agent.*" (learner/checkpoint_file.h). Load throws Error(kCorrupt) for a missing or mistyped
  // record, Error(kLayoutMismatch) for a checkpoint of other networks.
  void Save(CheckpointWriter& w) const;
  void Load(const CheckpointReader& r);

  // The values of the batch: V(obs) and V(bootstrap obs), with the current normaliser.
  void Values(const RolloutBatch& batch, std::vector<float>& values,
              std::vector<float>& bootstrap_values);

 private:
  void Normalise(const nets::MatrixRef& obs, nets::Matrix& out) const;
  void PpoStep(const std::vector<float>& advantages, UpdateReport& report);
  void TrpoStep(const std::vector<float>& advantages, UpdateReport& report);
  void FitValue(const std::vector<float>& returns, UpdateReport& report);
  void Gather(const std::vector<int>& idx, size_t begin, size_t end);

  OnPolicySettings settings_;
  policy::PolicyConfig policy_config_;
  bool normalise_;
  nets::GaussianPolicy policy_;
  nets::ValueFunction value_;
  nets::RunningNormaliser normaliser_;
  nets::Adam policy_adam_, value_adam_;
  std::mt19937_64 rng_;
  uint64_t updates_ = 0;
  // The current batch (normalised observations, actions, behaviour log-probs) and minibatches.
  nets::Matrix obs_n_, act_, mb_obs_, mb_act_;
  nets::RowVector old_logp_, mb_old_, mb_adv_, mb_ret_, logp_, ent_, d_logp_, d_ent_, d_v_;
  // BC data.
  nets::Matrix demo_obs_n_, demo_act_;
};

}  // namespace apprentice::learner::pofd
