// A receding-horizon shooting demonstrator for the small MuJoCo tasks (inverted-pendulum,
// inverted-double-pendulum, reacher and their sparse variants).
//
// Each step it copies the real environment's MuJoCo state (qpos, qvel) into a private clone of the
// task, and solves with Ceres (Levenberg–Marquardt, numeric central differences, controls bounded
// to the action box) for the control sequence u_0..u_{H-1} that minimises
//     Σ_t (C − r_t)²  +  ρ Σ_t ‖u_t‖²  (+ a task surrogate, see below)
// where r_t is the task's own dense reward of the rolled-out step t (the clone's Step, so the
// cost is exactly the env's reward code) and C its upper bound (10 for the double pendulum, 0 for
// the reacher). A step after termination counts as reward 0 (shortfall C). It applies u_0 and
// shifts the plan one step as the next warm start (MPC).
// InvertedPendulum's dense reward is a constant +1 while alive, which gives no gradient; there the
// stage residual is the hinge angle over the 0.2 rad termination bound plus small velocity and
// slider terms (a smooth surrogate of "stay alive"), documented as such.
// Cost per step: (max_iterations + 1) × (2·H·act_dim + 1) rollouts of H steps.
#pragma once

#include <memory>
#include <span>
#include <vector>

#include "core/envs/mujoco_env.h"
#include "tools/demos/demonstrator.h"

namespace apprentice::demo_tools {

struct ShootingOptions {
  int horizon = 0;             // 0: the task's default (pendulum 10, double pendulum 12, reacher 8)
  int max_iterations = 6;      // LM iterations per step
  double control_cost = 1e-3;  // ρ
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

  enum class Kind { kPendulum, kDoublePendulum, kReacher };
  // Evaluates the residual vector of the plan u (horizon × act_dim) from the state in qpos/qvel
  // (for the Ceres cost function).
  void Residuals(const double* u, double* residuals);
  int num_residuals() const;

 private:
  Kind kind_;
  ShootingOptions options_;
  int horizon_;
  int act_dim_;
  std::vector<float> low_, high_;
  std::unique_ptr<envs::Env> sim_owner_;
  envs::MujocoEnv* sim_ = nullptr;
  std::vector<double> qpos_, qvel_, plan_;
  std::vector<float> obs_, step_action_;
};

}  // namespace apprentice::demo_tools
