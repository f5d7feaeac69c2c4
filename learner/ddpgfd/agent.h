// The DDPGfD actor–critic (and, by settings, DDPG and TD3): networks, target networks,
// optimisers and one update from a sampled batch. No DDS: the learner process feeds it batches
// and ships what it returns (priorities, weights), so tests can drive it directly.
//
// One Update(batch):
//   1. targets with the target networks: y1 (1-step) and yn (n-step), see targets.h; TD3 takes
//      the min of two target critics at smoothed target actions;
//   2. critic step on  L = mean_b w_b [(Q − y1)² + λ1 (Q − yn)²] + λ2 ½|θ_Q|²  (w: importance
//      weights); with twin critics both are trained on the same targets;
//   3. actor pass a = π(s0): ∇a Q(s0, a) per sample gives the priority term and, on actor steps
//      (every policy_delay updates, never in critic-only pretraining), the actor gradient of
//      −mean Q(s0, π(s0)) + λ_BC · Σ_{demo, kept by the Q-filter} |π(s) − a_demo|² / N_demo;
//   4. Polyak update of the targets on actor steps;
//   5. priorities p = δ² + λ3 |∇a Q|² + ε, per sequence (targets.h).
// With policy.normalise_observations the agent keeps a running normaliser of the sampled
// observations (row 0 of each sequence) and feeds normalised inputs to every network.
// Invariant: the policy's layout is the one core/policy builds for this config, so its weights
// load into every actor. Not thread-safe. A fixed batch size allocates nothing per update.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <random>
#include <vector>

#include "core/common/side_thread.h"
#include "core/nets/critic.h"
#include "core/nets/deterministic_policy.h"
#include "core/nets/normaliser.h"
#include "core/nets/optimiser.h"
#include "core/policy/policy_config.h"
#include "core/replay/sample_batch.h"
#include "learner/checkpoint_file.h"
#include "learner/ddpgfd/settings.h"

namespace apprentice::learner::ddpgfd {

enum class UpdateMode {
  kTrain,           // critic and actor
  kPretrainCritic,  // demonstrations, critic only
  kPretrainBoth,    // demonstrations, critic and actor
};

struct UpdateReport {
  double critic_loss = 0;    // importance-weighted 1-step + λ1·n-step (+ L2 term)
  double critic_loss_1 = 0;  // weighted mean of (Q − y1)²
  double critic_loss_n = 0;  // weighted mean of (Q − yn)²
  double l2_loss = 0;
  double actor_loss = 0;  // −mean Q(s, π(s)) + BC, of the last actor step
  double bc_loss = 0;
  double mean_q = 0;  // mean Q(s0, a0)
  // The same split by where the sample came from, and Q(s0, π(s0)) of the agent's own samples:
  // a critic that rates the policy's actions above what its data earned shows here first.
  double mean_q_demo = 0, mean_q_agent = 0, mean_q_pi_agent = 0;
  bool has_demo = false, has_agent = false;
  double mean_abs_td = 0;  // mean |y1 − Q|
  double priority_mean = 0;
  double demo_fraction = 0;  // share of demonstrations in the batch
  double q_filter_kept = 0;  // share of demo samples the Q-filter kept (BC on)
  double critic_grad_norm = 0, actor_grad_norm = 0;
  bool actor_updated = false;
  bool finite = true;  // false: the loss was not finite; nothing was changed
};

class DdpgfdAgent {
 public:
  // Rewrites the rewards of a batch (B × (L−1), row-major; a copy of batch.rewards) before the
  // targets of every update, pretraining included: POfD shaping (sequence_shaping.h).
  using RewardRewriter =
      std::function<void(const replay::SampleBatch&, std::vector<float>& rewards)>;

  DdpgfdAgent(const DdpgfdSettings& settings, const policy::PolicyConfig& policy_config,
              uint64_t seed);

  const UpdateReport& Update(const replay::SampleBatch& batch, UpdateMode mode);
  // Priorities of the last Update, one per sequence (for PriorityUpdate).
  const std::vector<float>& priorities() const { return priorities_; }
  void set_reward_rewriter(RewardRewriter rewriter) { rewriter_ = std::move(rewriter); }
  // Of the last Update: the rewards its targets used (after the rewriter) and the targets
  // y1 (1 × B) and yn (1 × B; stale unless the n-step loss was on). For tests and diagnostics.
  const std::vector<float>& target_rewards() const { return rewards_; }
  const nets::RowVector& targets_1() const { return y1_; }
  const nets::RowVector& targets_n() const { return yn_; }

  nets::DeterministicPolicy& policy() { return policy_; }
  nets::DeterministicPolicy& target_policy() { return target_policy_; }
  nets::QCritic& critic() { return critic_; }
  nets::QCritic& target_critic() { return target_critic_; }
  nets::QCritic& critic2() { return critic2_; }
  nets::QCritic& target_critic2() { return target_critic2_; }
  // Null when observations are not normalised.
  const nets::RunningNormaliser* normaliser() const { return normalise_ ? &normaliser_ : nullptr; }
  const DdpgfdSettings& settings() const { return settings_; }
  uint64_t updates() const { return updates_; }
  uint64_t actor_updates() const { return actor_updates_; }

  // Networks, targets, optimiser states, normaliser, counters and the noise generator under
  // "agent.*". Load throws Error(kLayoutMismatch) for a checkpoint of other networks.
  void Save(CheckpointWriter& w) const;
  void Load(const CheckpointReader& r);

 private:
  // One critic's regression step on the targets y1_/yn_; dq is its own scratch (the twin critics
  // may step at once). record: this is critic 1, whose TD errors, Q values and losses the report
  // and the priorities take. Returns false (and takes no step) on a non-finite loss.
  bool CriticStep(nets::QCritic& critic, nets::Adam& opt, const nets::MatrixRef& obs0, bool with_n,
                  bool record, nets::RowVector& dq);

  DdpgfdSettings settings_;
  bool normalise_ = false;
  nets::DeterministicPolicy policy_, target_policy_;
  nets::QCritic critic_, target_critic_, critic2_, target_critic2_;
  nets::Adam actor_opt_, critic_opt_, critic2_opt_;
  nets::RunningNormaliser normaliser_;
  std::mt19937_64 rng_;
  RewardRewriter rewriter_;
  uint64_t updates_ = 0, actor_updates_ = 0;
  UpdateReport report_;
  // With twin critics and settings.parallel_critics: critic 2's share of every update (its target
  // values, its step) runs here while this thread does critic 1's. Null otherwise.
  std::unique_ptr<SideThread> side_;  // only with twin critics
  // Workspaces, sized on first use.
  nets::Matrix obs0_raw_, act0_, next_raw_, obs0_norm_, next_norm_, a_next_, obs_cat_, act_cat_,
      d_act_;
  nets::RowVector q_next_, q2_, y1_, yn_, q_data_, dq_, dq2_, delta_sq_, dq_actor_,
      current_weights_;
  std::vector<float> rewards_, priorities_;
  std::vector<uint32_t> demo_index_;
  std::vector<uint8_t> mask_;
};

}  // namespace apprentice::learner::ddpgfd
