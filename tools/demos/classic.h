// Analytic demonstrators for the two classic-control tasks (cartpole, mountaincar and their
// sparse variants), which have no MuJoCo state to shoot through.
//   CartPole: a linear state feedback u = k·[x, ẋ, θ, θ̇] with k = (1, 1.5, 20, 3) — the sign
//     pattern and rough size of the LQR gain of the linearised cart–pole (push towards the side
//     the pole leans to, with a small cart-centring term) — then a = clamp(u, ±1), which the
//     discrete task bins (a ≥ 0 pushes right).
//   MountainCar: energy pumping, push in the direction of the velocity (right when at rest), so
//     every swing adds energy until the car clears the hill; a = ±1 (bins 0 and 2).
#pragma once

#include "tools/demos/demonstrator.h"

namespace apprentice::demo_tools {

class CartPoleController final : public Demonstrator {
 public:
  void Act(envs::Env& env, std::span<const float> obs, std::span<float> action) override;
};

class MountainCarController final : public Demonstrator {
 public:
  void Act(envs::Env& env, std::span<const float> obs, std::span<float> action) override;
};

}  // namespace apprentice::demo_tools
