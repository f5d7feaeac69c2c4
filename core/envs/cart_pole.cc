#include "core/envs/cart_pole.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace apprentice::envs {
namespace {

constexpr double kGravity = 9.8;
constexpr double kCartMass = 1.0;
constexpr double kPoleMass = 0.1;
constexpr double kTotalMass = kCartMass + kPoleMass;
constexpr double kHalfLength = 0.5;
constexpr double kPoleMassLength = kPoleMass * kHalfLength;
constexpr double kForce = 10.0;
constexpr double kTau = 0.02;
constexpr double kThetaLimit = 12.0 * 2.0 * std::numbers::pi / 360.0;
constexpr double kXLimit = 2.4;

EnvSpec Spec(bool continuous) {
  EnvSpec spec = BoxSpec(continuous ? "cartpole-continuous" : "cartpole", 4, 1, -1, 1, 500);
  spec.discrete = !continuous;
  spec.num_actions = continuous ? 0 : 2;
  return spec;
}

}  // namespace

CartPole::CartPole(const Config& config, bool continuous)
    : EpisodicEnv(Spec(continuous), config), config_(config), continuous_(continuous) {}

std::unique_ptr<Env> CartPole::Clone() const {
  return std::make_unique<CartPole>(config_, continuous_);
}

bool CartPole::pole_up() const {
  return std::abs(state_[0]) <= kXLimit && std::abs(state_[2]) <= kThetaLimit;
}

void CartPole::SetState(double x, double x_dot, double theta, double theta_dot) {
  state_[0] = x;
  state_[1] = x_dot;
  state_[2] = theta;
  state_[3] = theta_dot;
}

void CartPole::ResetState(Rng& rng) {
  for (double& s : state_) s = rng.Uniform(-0.05, 0.05);
}

StepResult CartPole::Advance(std::span<const float> action) {
  const double force = continuous_ ? kForce * std::clamp(static_cast<double>(action[0]), -1.0, 1.0)
                                   : (ContinuousToDiscrete(action[0], 2) == 1 ? kForce : -kForce);
  auto& [x, x_dot, theta, theta_dot] = state_;
  const double cos_t = std::cos(theta);
  const double sin_t = std::sin(theta);
  const double temp = (force + kPoleMassLength * theta_dot * theta_dot * sin_t) / kTotalMass;
  const double theta_acc = (kGravity * sin_t - cos_t * temp) /
                           (kHalfLength * (4.0 / 3.0 - kPoleMass * cos_t * cos_t / kTotalMass));
  const double x_acc = temp - kPoleMassLength * theta_acc * cos_t / kTotalMass;
  x += kTau * x_dot;
  x_dot += kTau * x_acc;
  theta += kTau * theta_dot;
  theta_dot += kTau * theta_acc;
  StepResult result;
  result.terminated = !pole_up();
  result.reward = result.dense_reward = 1.0;
  return result;
}

void CartPole::Observe(std::span<float> obs) const {
  for (int i = 0; i < 4; ++i) obs[i] = static_cast<float>(state_[i]);
}

}  // namespace apprentice::envs
