// Inverse kinematics of the 7-DoF insertion arm, solved with Ceres: least squares on the pose
// error of the tool tip site,
//     residual = [ w_p (p(q) − p*) ;  w_o · log(R*ᵀ R(q)) ;  √λ (q − q_seed) ]
// (position in m, orientation as the rotation vector of the error in rad, a small pull towards
// the seed so the 7-DoF redundancy resolves near the current posture), with the joint ranges as
// Ceres parameter bounds. Forward kinematics is MuJoCo's own (mj_kinematics on a scratch mjData);
// derivatives are central numeric differences.
#pragma once

#include <array>
#include <span>

#include "core/envs/insertion.h"
#include "core/envs/mujoco_model.h"

namespace apprentice::demo_tools {

struct IkOptions {
  double position_weight = 1.0;       // per m
  double orientation_weight = 0.3;    // per rad (0.3 rad error weighs like 9 cm... squared)
  double seed_weight = 1e-4;          // λ
  int max_iterations = 50;
};

struct IkResult {
  std::array<double, envs::InsertionEnv::kJoints> q{};
  double position_error = 0.0;     // ‖p(q) − p*‖, m
  double orientation_error = 0.0;  // angle of R*ᵀ R(q), rad
};

// Not thread-safe (one scratch mjData). The model must outlive the solver.
class ArmIk {
 public:
  static constexpr int kJoints = envs::InsertionEnv::kJoints;
  explicit ArmIk(const mjModel* model, const IkOptions& options = {});

  // Solves for the joints (j1..j7) that put the tool tip at target, starting from seed (which
  // also regularises). Other joints of the model keep their qpos0 values.
  IkResult Solve(const envs::Pose& target, std::span<const double> seed);
  // Tool tip pose at joints q.
  envs::Pose Forward(std::span<const double> q);
  // Joint range of joint i: [low, high] (±π when the joint is unlimited).
  std::array<double, 2> range(int i) const { return range_[i]; }

 private:
  const mjModel* model_;
  IkOptions options_;
  envs::UniqueMjData scratch_;
  std::array<int, kJoints> qpos_adr_{};
  std::array<std::array<double, 2>, kJoints> range_{};
  int site_;
  friend struct PoseResidual;
};

// Orientation difference angle between two quaternions (w, x, y, z), in [0, π].
double QuatAngle(const std::array<double, 4>& a, const std::array<double, 4>& b);

}  // namespace apprentice::demo_tools
