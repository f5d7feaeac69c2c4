#include "learner/pofd/iteration.h"

#include "core/common/error.h"
#include "core/demos/reader.h"
#include "core/discriminator/settings.h"
#include "core/envs/registry.h"
#include "core/policy/policy_config.h"

namespace apprentice::learner::pofd {

double ShapeBatch(shaping::DiscriminatorModel& model, const shaping::ShapingTerms& terms,
                  RolloutBatch& batch) {
  if (batch.size() == 0) return 0.0;
  const auto logits = model.Logits(batch.obs(), batch.actions());
  const std::span<const float> l(logits.data(), static_cast<size_t>(logits.cols()));
  shaping::ShapeRewards(batch.rewards(), l, terms, batch.training_rewards());
  double bonus = 0;
  for (float v : l) bonus += shaping::NegLogDw(v);
  return bonus / static_cast<double>(batch.size());
}

demos::DemoDataset LoadRunDemos(const Config& config, const envs::EnvSpec& spec) {
  demos::ReadOptions ro;
  ro.expected_obs_dim = spec.obs_dim;
  ro.expected_act_dim = spec.act_dim;
  ro.task_name = spec.name;
  const std::string path = config.Get<std::string>("demos.path");
  return demos::FirstEpisodes(demos::ReadDataset(path, ro), config.Get<int>("demos.episodes", 0));
}

namespace {
envs::EnvSpec SpecOf(const Config& config) {
  return envs::MakeEnv(config.Get<std::string>("task.name"), config.Section("task"))->spec();
}
}  // namespace

LocalRunner::LocalRunner(const Config& config, int num_envs)
    : settings_(ReadOnPolicySettings(config)),
      spec_(SpecOf(config)),
      agent_(settings_, policy::ReadPolicyConfig(config, spec_), settings_.seed),
      rollouts_(config.Get<std::string>("task.name"), config.Section("task"),
                agent_.policy_config(), num_envs, settings_.seed),
      batch_(spec_.obs_dim, spec_.act_dim) {
  if (settings_.optimiser == Optimiser::kBc) {
    agent_.SetDemonstrations(LoadRunDemos(config, spec_));
  } else if (settings_.uses_discriminator()) {
    const discriminator::DiscriminatorSettings ds =
        discriminator::ReadDiscriminatorSettings(config);
    trainer_ = std::make_unique<discriminator::DiscriminatorTrainer>(ds, spec_,
                                                                     LoadRunDemos(config, spec_));
    updates_per_round_ = ds.updates_per_round;
  }
}

IterationLog LocalRunner::Iterate() {
  IterationLog log;
  log.iteration = ++iteration_;
  if (settings_.optimiser == Optimiser::kBc) {
    log.update = agent_.BcUpdate(settings_.bc.updates_per_iteration);
    log.env_steps = rollouts_.env_steps();
    return log;
  }
  batch_.Clear();
  rollouts_.Collect(agent_, iteration_, static_cast<int>(settings_.batch_steps), batch_);
  log.env_steps = rollouts_.env_steps();
  log.episodes = rollouts_.TakeStats();
  const shaping::ShapingTerms terms = settings_.shaping.At(log.env_steps);
  log.lambda1 = terms.lambda1;
  if (trainer_) {
    // Algorithm 1: D_w from this iteration's policy pairs and the demonstrations, then rewrite.
    trainer_->AddPolicySteps(
        std::span<const float>(batch_.obs().data(), batch_.size() * spec_.obs_dim),
        std::span<const float>(batch_.actions().data(), batch_.size() * spec_.act_dim),
        batch_.rewards(), static_cast<int>(batch_.size()));
    log.discriminator = trainer_->Train(updates_per_round_);
    log.mean_bonus = ShapeBatch(trainer_->model(), terms, batch_);
  } else if (terms.env_weight != 1.0f) {
    for (auto& r : batch_.training_rewards()) r *= terms.env_weight;
  }
  log.update = agent_.Update(batch_);
  agent_.ObserveBatch(batch_);
  return log;
}

}  // namespace apprentice::learner::pofd
