#include "core/envs/mountain_car.h"

#include <algorithm>
#include <cmath>

namespace apprentice::envs {
namespace {

constexpr double kMinPosition = -1.2;
constexpr double kMaxPosition = 0.6;
constexpr double kMaxSpeed = 0.07;

EnvSpec Spec(bool continuous) {
  EnvSpec spec = BoxSpec(continuous ? "mountaincar-continuous" : "mountaincar", 2, 1, -1, 1,
                         continuous ? 999 : 200);
  spec.discrete = !continuous;
  spec.num_actions = continuous ? 0 : 3;
  return spec;
}

}  // namespace

MountainCar::MountainCar(const Config& config, bool continuous)
    : EpisodicEnv(Spec(continuous), config), config_(config), continuous_(continuous) {}

std::unique_ptr<Env> MountainCar::Clone() const {
  return std::make_unique<MountainCar>(config_, continuous_);
}

void MountainCar::SetState(double position, double velocity) {
  position_ = position;
  velocity_ = velocity;
}

void MountainCar::ResetState(Rng& rng) {
  position_ = rng.Uniform(-0.6, -0.4);
  velocity_ = 0.0;
}

StepResult MountainCar::Advance(std::span<const float> action) {
  const double a = std::clamp(static_cast<double>(action[0]), -1.0, 1.0);
  const double push = continuous_ ? 0.0015 * a : 0.001 * (ContinuousToDiscrete(action[0], 3) - 1);
  velocity_ =
      std::clamp(velocity_ + push - 0.0025 * std::cos(3.0 * position_), -kMaxSpeed, kMaxSpeed);
  position_ = std::clamp(position_ + velocity_, kMinPosition, kMaxPosition);
  if (position_ == kMinPosition && velocity_ < 0.0) velocity_ = 0.0;
  StepResult result;
  result.terminated = at_goal();
  result.success = result.terminated;
  result.dense_reward = continuous_ ? (result.terminated ? 100.0 : 0.0) - 0.1 * a * a : -1.0;
  result.reward = result.dense_reward;
  return result;
}

void MountainCar::Observe(std::span<float> obs) const {
  obs[0] = static_cast<float>(position_);
  obs[1] = static_cast<float>(velocity_);
}

}  // namespace apprentice::envs
