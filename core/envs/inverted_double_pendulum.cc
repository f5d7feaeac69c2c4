#include "core/envs/inverted_double_pendulum.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace apprentice::envs {

InvertedDoublePendulum::InvertedDoublePendulum(const Config& config)
    : InvertedDoublePendulum(config, LoadTaskModel("inverted_double_pendulum", config)) {}

InvertedDoublePendulum::InvertedDoublePendulum(const Config& config, LoadedModel model)
    : MujocoEnv(BoxSpec("inverted-double-pendulum", 9, 1, -1, 1, 1000), config, std::move(model),
                5),
      slider_(lookup().Joint("slider")),
      hinge_(lookup().Joint("hinge")),
      hinge2_(lookup().Joint("hinge2")),
      tip_(lookup().Site("tip")),
      noise_(config.Get<double>("reset_noise_scale", 0.1, {"scale of the initial-state noise"})) {}

std::unique_ptr<Env> InvertedDoublePendulum::Clone() const {
  return std::make_unique<InvertedDoublePendulum>(config(), loaded_model());
}

double InvertedDoublePendulum::cos_first_angle() const {
  return std::cos(data()->qpos[hinge_.qpos]);
}

void InvertedDoublePendulum::ResetState(Rng& rng) {
  ResetWithNoise(rng, noise_, noise_, Noise::kNormal);
}

StepResult InvertedDoublePendulum::Advance(std::span<const float> action) {
  Simulate(action);
  const mjData* d = data();
  const double x = d->site_xpos[3 * tip_];
  const double z = d->site_xpos[3 * tip_ + 2];
  const double v1 = d->qvel[hinge_.dof];
  const double v2 = d->qvel[hinge2_.dof];
  StepResult result;
  result.terminated = z <= 1.0;
  const double alive = result.terminated ? 0.0 : 10.0;
  result.dense_reward =
      alive - (0.01 * x * x + (z - 2.0) * (z - 2.0)) - (1e-3 * v1 * v1 + 5e-3 * v2 * v2);
  result.reward = result.dense_reward;
  return result;
}

void InvertedDoublePendulum::Observe(std::span<float> obs) const {
  const mjData* d = data();
  const double q1 = d->qpos[hinge_.qpos];
  const double q2 = d->qpos[hinge2_.qpos];
  auto clip = [](double v) { return static_cast<float>(std::clamp(v, -10.0, 10.0)); };
  obs[0] = static_cast<float>(d->qpos[slider_.qpos]);
  obs[1] = static_cast<float>(std::sin(q1));
  obs[2] = static_cast<float>(std::sin(q2));
  obs[3] = static_cast<float>(std::cos(q1));
  obs[4] = static_cast<float>(std::cos(q2));
  obs[5] = clip(d->qvel[slider_.dof]);
  obs[6] = clip(d->qvel[hinge_.dof]);
  obs[7] = clip(d->qvel[hinge2_.dof]);
  obs[8] = clip(d->qfrc_constraint[slider_.dof]);
}

}  // namespace apprentice::envs
