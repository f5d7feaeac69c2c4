// A standing-balance LQR for the humanoid tasks (humanoid and its sparse variants), in the manner
// of MuJoCo's LQR balancing tutorial: linearise the body about a standing equilibrium and hold it
// there with u = u0 − K·δx.
//
//   Equilibrium: the model's reference pose qpos0 (built standing) with the knees slightly bent
//     (qpos0's straight knee is outside the knee's range), the root height and the hips' pitch
//     solved (damped Newton) so that the floor carries the weight and the centre of mass is over
//     the feet: the inverse-dynamics root force z and pitch moment (mj_inverse, qvel = qacc = 0)
//     vanish; u0 = the inverse-dynamics joint torques / gear.
//   Model: mjd_transitionFD (centred differences) about (qpos*, 0, u0), composed over the task's
//     frame skip, A_env = A^s, B_env = (I + A + … + A^{s−1})·B, since an action is held s physics
//     steps.
//   Cost: δx = [mj_differentiatePos(qpos*, qpos), qvel]; Q penalises the horizontal offset of the
//     centre of mass from the midpoint of the feet (balance_cost·JᵀJ, J the xy rows of the COM
//     Jacobian minus the feet's) and each hinge's deviation (joint_cost on abdomen and legs,
//     arm_cost on the arms); velocities are free; R = control_cost·I. K from the discrete Riccati
//     equation, iterated to convergence.
// The humanoid's feet are spheres, so it stands on two points and its pitch is unactuated (an
// acrobot-like balance through the hips). Without noise it stands an episode's 1000 steps from
// every reset tried (seeds 1–6); action noise of σ 0.1 topples it in about half the episodes,
// which is what makes its episodes imperfect.
#pragma once

#include <Eigen/Dense>
#include <vector>

#include "tools/demos/demonstrator.h"

namespace apprentice::demo_tools {

struct BalanceLqrOptions {
  double balance_cost = 1000.0;
  double joint_cost = 3.0;
  double arm_cost = 0.3;
  // R: high enough that the gains stay inside the ±0.4 action box (at 1–30 they saturate and the
  // body falls within 50–200 steps; 300 stands 1000 steps from every reset tried).
  double control_cost = 300.0;
  double knee_angle = -0.1;  // rad: the knees' bend in the equilibrium
};

// Not thread-safe. Throws Error(kInvalidArgument) unless env is a MuJoCo humanoid task, or
// kInternal when no equilibrium height or no converged Riccati solution is found.
class BalanceLqr final : public Demonstrator {
 public:
  explicit BalanceLqr(const envs::Env& env, const BalanceLqrOptions& options = {});
  void Act(envs::Env& env, std::span<const float> obs, std::span<float> action) override;
  const Eigen::MatrixXd& gain() const { return gain_; }
  const std::vector<double>& equilibrium_control() const { return u0_; }

 private:
  std::vector<double> qpos_eq_;  // the equilibrium pose
  std::vector<double> u0_;       // its holding controls
  std::vector<double> low_, high_;
  Eigen::MatrixXd gain_;    // nu × 2nv
  Eigen::VectorXd dx_, u_;  // Act's scratch: the state deviation and the feedback
};

}  // namespace apprentice::demo_tools
