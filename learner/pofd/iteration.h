// One POfD iteration's pieces shared by the DDS learner and in-process runs (tests, benchmark):
// shaping a batch with the newest discriminator, and LocalRunner, the whole of Algorithm 1 in one
// process (rollouts with LocalRollouts, D_w trained by discriminator::DiscriminatorTrainer,
// rewards rewritten, PPO/TRPO update; or BC).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>

#include "core/common/config.h"
#include "core/demos/dataset.h"
#include "core/discriminator/trainer.h"
#include "core/shaping/discriminator_model.h"
#include "learner/pofd/agent.h"
#include "learner/pofd/local_rollouts.h"
#include "learner/pofd/rollout.h"
#include "learner/pofd/settings.h"

namespace apprentice::learner::pofd {

// batch.training_rewards() = w_env·r + λ1·(−log D_w(s, a)) for every step, with model (the
// newest discriminator). Returns the mean of −log D_w over the batch.
double ShapeBatch(shaping::DiscriminatorModel& model, const shaping::ShapingTerms& terms,
                  RolloutBatch& batch);

// The demonstrations of a run: demos.path, first demos.episodes episodes.
demos::DemoDataset LoadRunDemos(const Config& config, const envs::EnvSpec& spec);

struct IterationLog {
  uint64_t iteration = 0, env_steps = 0;
  UpdateReport update;
  discriminator::TrainReport discriminator;
  double mean_bonus = 0;
  double lambda1 = 0;
  EpisodeStats episodes;  // training episodes finished during this iteration's rollouts
};

class LocalRunner {
 public:
  // config: a run config (task, algorithm, policy, learner, discriminator, demos).
  LocalRunner(const Config& config, int num_envs);
  IterationLog Iterate();
  double Evaluate(int episodes, uint64_t seed) {
    return rollouts_.Evaluate(agent_, episodes, seed);
  }
  OnPolicyAgent& agent() { return agent_; }
  const OnPolicySettings& settings() const { return settings_; }
  discriminator::DiscriminatorTrainer* discriminator() { return trainer_.get(); }
  uint64_t env_steps() const { return rollouts_.env_steps(); }

 private:
  OnPolicySettings settings_;
  envs::EnvSpec spec_;
  OnPolicyAgent agent_;
  LocalRollouts rollouts_;
  std::unique_ptr<discriminator::DiscriminatorTrainer> trainer_;
  int updates_per_round_ = 0;
  RolloutBatch batch_;
  uint64_t iteration_ = 0;
};

}  // namespace apprentice::learner::pofd
