#include "core/envs/inverted_pendulum.h"

#include <cmath>
#include <utility>

namespace apprentice::envs {

InvertedPendulum::InvertedPendulum(const Config& config)
    : InvertedPendulum(config, LoadTaskModel("inverted_pendulum", config)) {}

InvertedPendulum::InvertedPendulum(const Config& config, LoadedModel model)
    : MujocoEnv(BoxSpec("inverted-pendulum", 4, 1, -3, 3, 1000), config, std::move(model), 2),
      slider_(lookup().Joint("slider")),
      hinge_(lookup().Joint("hinge")),
      noise_(config.Get<double>("reset_noise_scale", 0.01, {"scale of the initial-state noise"})) {}

std::unique_ptr<Env> InvertedPendulum::Clone() const {
  return std::make_unique<InvertedPendulum>(config(), loaded_model());
}

void InvertedPendulum::ResetState(Rng& rng) {
  ResetWithNoise(rng, noise_, noise_, Noise::kUniform);
}

StepResult InvertedPendulum::Advance(std::span<const float> action) {
  Simulate(action);
  const mjData* d = data();
  const double angle = d->qpos[hinge_.qpos];
  const bool finite = std::isfinite(d->qpos[slider_.qpos]) && std::isfinite(angle) &&
                      std::isfinite(d->qvel[slider_.dof]) && std::isfinite(d->qvel[hinge_.dof]);
  StepResult result;
  result.terminated = !finite || std::abs(angle) > 0.2;
  result.reward = result.dense_reward = result.terminated ? 0.0 : 1.0;
  return result;
}

void InvertedPendulum::Observe(std::span<float> obs) const {
  const mjData* d = data();
  obs[0] = static_cast<float>(d->qpos[slider_.qpos]);
  obs[1] = static_cast<float>(d->qpos[hinge_.qpos]);
  obs[2] = static_cast<float>(d->qvel[slider_.dof]);
  obs[3] = static_cast<float>(d->qvel[hinge_.dof]);
}

}  // namespace apprentice::envs
