// CartPole (Gym's classic analytic system, v1 limits): state [x, ẋ, θ, θ̇], Euler steps of 20 ms,
// force ±10 N; reward +1 per step; terminates when |x| > 2.4 or |θ| > 12°; 500 steps.
// Discrete form (POfD): actions {0: push left, 1: push right}, given as one float in [-1, 1]
// binned by ContinuousToDiscrete (a < 0 → 0, a ≥ 0 → 1). Continuous form: force = 10·clamp(a).
#pragma once

#include <memory>

#include "core/common/config.h"
#include "core/envs/episodic_env.h"

namespace apprentice::envs {

class CartPole final : public EpisodicEnv {
 public:
  explicit CartPole(const Config& config = Config(), bool continuous = false);
  std::unique_ptr<Env> Clone() const override;
  // Whether the cart and pole are inside the limits: what the TYPE2 stay-up count uses.
  bool pole_up() const;
  // [x, ẋ, θ, θ̇]; for tests and demonstrators.
  void SetState(double x, double x_dot, double theta, double theta_dot);

 private:
  void ResetState(Rng& rng) override;
  StepResult Advance(std::span<const float> action) override;
  void Observe(std::span<float> obs) const override;

  Config config_;
  bool continuous_;
  double state_[4] = {};
};

}  // namespace apprentice::envs
