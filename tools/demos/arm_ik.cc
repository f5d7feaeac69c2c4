#include "tools/demos/arm_ik.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "core/common/error.h"

namespace apprentice::demo_tools {

struct PoseResidual {
  ArmIk* ik;
  envs::Pose target;
  std::array<double, ArmIk::kJoints> seed;
  bool operator()(const double* q, double* residual) const {
    const envs::Pose pose = ik->Forward(std::span<const double>(q, ArmIk::kJoints));
    const IkOptions& o = ik->options_;
    for (int i = 0; i < 3; ++i) residual[i] = o.position_weight * (pose.pos[i] - target.pos[i]);
    // Rotation vector of target⁻¹ ⊗ current.
    double inv[4], err[4], vel[3];
    mju_negQuat(inv, target.quat.data());
    mju_mulQuat(err, inv, pose.quat.data());
    if (err[0] < 0) {
      for (double& e : err) e = -e;
    }
    mju_quat2Vel(vel, err, 1.0);
    for (int i = 0; i < 3; ++i) residual[3 + i] = o.orientation_weight * vel[i];
    const double w = std::sqrt(o.seed_weight);
    for (int i = 0; i < ArmIk::kJoints; ++i) residual[6 + i] = w * (q[i] - seed[i]);
    return true;
  }
};

double QuatAngle(const std::array<double, 4>& a, const std::array<double, 4>& b) {
  const double dot = std::abs(a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3]);
  return 2.0 * std::acos(std::clamp(dot, 0.0, 1.0));
}

ArmIk::ArmIk(const mjModel* model, const IkOptions& options)
    : model_(model), options_(options), scratch_(mj_makeData(model)) {
  static const char* kNames[kJoints] = {"j1", "j2", "j3", "j4", "j5", "j6", "j7"};
  for (int i = 0; i < kJoints; ++i) {
    const int id = mj_name2id(model, mjOBJ_JOINT, kNames[i]);
    if (id < 0) throw Error(ErrorCode::kModel, std::string("arm IK: model has no joint '") + kNames[i] + "'");
    qpos_adr_[i] = model->jnt_qposadr[id];
    range_[i] = model->jnt_limited[id] ? std::array<double, 2>{model->jnt_range[2 * id], model->jnt_range[2 * id + 1]}
                                       : std::array<double, 2>{-M_PI, M_PI};
  }
  site_ = mj_name2id(model, mjOBJ_SITE, "tool_tip");
  if (site_ < 0) throw Error(ErrorCode::kModel, "arm IK: model has no site 'tool_tip'");
}

envs::Pose ArmIk::Forward(std::span<const double> q) {
  for (int i = 0; i < kJoints; ++i) scratch_->qpos[qpos_adr_[i]] = q[i];
  mj_kinematics(model_, scratch_.get());
  envs::Pose pose;
  std::copy_n(scratch_->site_xpos + 3 * site_, 3, pose.pos.begin());
  mju_mat2Quat(pose.quat.data(), scratch_->site_xmat + 9 * site_);
  return pose;
}

IkResult ArmIk::Solve(const envs::Pose& target, std::span<const double> seed) {
  IkResult result;
  for (int i = 0; i < kJoints; ++i) result.q[i] = std::clamp(seed[i], range_[i][0], range_[i][1]);
  auto* functor = new PoseResidual{this, target, result.q};
  ceres::Problem problem;
  problem.AddResidualBlock(
      new ceres::NumericDiffCostFunction<PoseResidual, ceres::CENTRAL, 6 + kJoints, kJoints>(functor), nullptr,
      result.q.data());
  for (int i = 0; i < kJoints; ++i) {
    problem.SetParameterLowerBound(result.q.data(), i, range_[i][0]);
    problem.SetParameterUpperBound(result.q.data(), i, range_[i][1]);
  }
  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::DENSE_QR;
  solver.max_num_iterations = options_.max_iterations;
  solver.function_tolerance = 1e-12;
  solver.parameter_tolerance = 1e-12;
  solver.gradient_tolerance = 1e-14;
  solver.num_threads = 1;
  solver.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(solver, &problem, &summary);
  const envs::Pose reached = Forward(result.q);
  double sq = 0.0;
  for (int i = 0; i < 3; ++i) sq += (reached.pos[i] - target.pos[i]) * (reached.pos[i] - target.pos[i]);
  result.position_error = std::sqrt(sq);
  result.orientation_error = QuatAngle(reached.quat, target.quat);
  return result;
}

}  // namespace apprentice::demo_tools
