// A receding-horizon shooting demonstrator for the small MuJoCo tasks (inverted-pendulum,
// inverted-double-pendulum, reacher and their sparse variants).
//
// Each step it copies the real environment's mjData (mj_copyData: the exact state) into a scratch
// mjData, and solves with Ceres (Levenberg–Marquardt, forward numeric differences, controls
// bounded to the action box) for a control sequence u_0..u_{H-1} — piecewise linear through one
// free control per knot_steps steps, so a horizon long enough to see the cart's drift stays a
// small problem — rolled out with the task's own model and frame skip (ctrl = u, mj_step ×
// frame_skip, as MujocoEnv::Simulate does), that minimises
//     Σ_t (C − r_t)  +  ρ Σ_t ‖u_t‖²  (+ surrogate terms, below)
// i.e. the negative dense reward over the horizon (C its upper bound) plus a control cost, with
// the shortfall C − r_t written as a sum of squares:
//   double pendulum: 10 − r = (0.1 x_tip)² + (z_tip − 2)² + 1e-3 θ̇1² + 5e-3 θ̇2² while alive;
//   reacher:         −r = (√‖tip − target‖)² + ‖a‖² (ρ = 1 there: the reward's own ‖a‖² term).
// Surrogates (documented choices, needed by a finite horizon, not part of the reward):
//   both pendulums: cart-centring residuals rail_weight·x and cart_velocity_weight·ẋ (the rail
//     ends at ±1 m; a cart that drifts into the end stop drops the pole);
//   double pendulum: angle_weight·(θ1, θ1 + θ2), the poles' absolute angles, which stand for the
//     alive bonus (the reward is nearly flat until the poles have fallen: a 0.1 rad lean moves the
//     tip by millimetres, and termination itself is a discontinuity numeric derivatives cannot use);
//   inverted pendulum: its dense reward is a constant +1 while alive (no gradient), so the stage
//     is the hinge angle over its 0.2 rad termination bound plus 0.1·θ̇ and the cart terms.
// It applies u_0 and shifts the plan one step as the next warm start (MPC).
// Cost per step: about (max_iterations + 1) × (knots·act_dim + 1) rollouts of H steps.
#pragma once

#include <memory>
#include <span>
#include <vector>

#include "core/envs/mujoco_env.h"
#include "tools/demos/demonstrator.h"

namespace apprentice::demo_tools {

struct ShootingOptions {
  int horizon = 0;     // steps; 0: the task's default (pendulum 30, double pendulum 16, reacher 12)
  int knot_steps = 0;  // steps each optimised control is held for; 0: default (3, 2, 2)
  int max_iterations = 3;      // LM iterations per step
  double control_cost = 1e-3;  // ρ
  double rail_weight = 1.0;    // pendulums: weight of the cart-centring residual (per m)
  double cart_velocity_weight = 2.0;  // pendulums: weight of the cart-velocity residual (per m/s)
  double angle_weight = 5.0;   // double pendulum: weight of the pole-angle residuals (per rad)
};

// The MuJoCo task inside env (env itself, or the task a sparse wrapper holds); nullptr if none.
envs::MujocoEnv* UnwrapMujoco(envs::Env& env);

// Not thread-safe. Throws Error(kInvalidArgument) for a task it does not know.
class ShootingDemonstrator final : public Demonstrator {
 public:
  ShootingDemonstrator(const envs::Env& env, const ShootingOptions& options = {});
  ~ShootingDemonstrator() override;
  void BeginEpisode(envs::Env& env, std::span<const float> obs) override;
  void Act(envs::Env& env, std::span<const float> obs, std::span<float> action) override;
  int horizon() const { return horizon_; }
  int knot_steps() const { return knot_steps_; }

  enum class Kind { kPendulum, kDoublePendulum, kReacher };
  // Evaluates the residual vector of the plan u (horizon × act_dim) from the state in qpos/qvel
  // (for the Ceres cost function).
  void Residuals(const double* u, double* residuals);
  int num_residuals() const;
  // Control i at step t of the plan given by knots (piecewise linear, clipped by the caller).
  double Control(const double* knots, int t, int i) const;

 private:
  Kind kind_;
  ShootingOptions options_;
  int horizon_;
  int knot_steps_;
  int knots_;
  int act_dim_;
  std::vector<float> low_, high_;
  std::unique_ptr<envs::Env> sim_owner_;
  envs::MujocoEnv* sim_ = nullptr;
  int tip_site_ = -1, fingertip_body_ = -1, target_body_ = -1;
  envs::UniqueMjData start_, scratch_;  // the real state at Act(); the rollout's state
  std::vector<double> plan_;
};

}  // namespace apprentice::demo_tools
