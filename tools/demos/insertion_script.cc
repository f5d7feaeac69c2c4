#include "tools/demos/insertion_script.h"

#include <algorithm>
#include <cmath>

#include "core/common/error.h"

namespace apprentice::demo_tools {
namespace {

const envs::InsertionEnv& AsInsertion(const envs::Env& env) {
  const auto* arm = dynamic_cast<const envs::InsertionEnv*>(&env);
  if (!arm)
    throw Error(ErrorCode::kInvalidArgument,
                "insertion script: task '" + env.spec().name + "' is not an arm insertion task");
  return *arm;
}

// Half turn about the quaternion's own z axis: q ⊗ (0, 0, 0, 1).
std::array<double, 4> HalfTurnAboutZ(const std::array<double, 4>& q) {
  const double z[4] = {0, 0, 0, 1};
  std::array<double, 4> out;
  mju_mulQuat(out.data(), q.data(), z);
  return out;
}

// Spherical interpolation from a towards b by at most max_angle.
std::array<double, 4> RotateTowards(std::array<double, 4> a, std::array<double, 4> b, double max_angle) {
  double dot = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
  if (dot < 0) {
    for (double& v : b) v = -v;
    dot = -dot;
  }
  const double angle = 2.0 * std::acos(std::clamp(dot, 0.0, 1.0));
  if (angle <= max_angle || angle < 1e-9) return b;
  const double t = max_angle / angle;
  const double half = angle / 2;
  const double wa = std::sin((1 - t) * half) / std::sin(half), wb = std::sin(t * half) / std::sin(half);
  std::array<double, 4> out;
  for (int i = 0; i < 4; ++i) out[i] = wa * a[i] + wb * b[i];
  mju_normalize4(out.data());
  return out;
}

}  // namespace

InsertionScript::InsertionScript(const envs::Env& env, const InsertionScriptOptions& options)
    : options_(options), ik_(AsInsertion(env).model(), options.ik) {}

void InsertionScript::BeginEpisode(envs::Env& env, std::span<const float>) {
  const auto& arm = AsInsertion(env);
  phase_ = Phase::kApproach;
  goal_ = arm.GoalPose();
  if (arm.spec().name.starts_with("clip")) {
    const auto flipped = HalfTurnAboutZ(goal_.quat);
    const auto tool = arm.EndEffectorPose().quat;
    if (QuatAngle(flipped, tool) < QuatAngle(goal_.quat, tool)) goal_.quat = flipped;
  }
}

void InsertionScript::Act(envs::Env& env, std::span<const float>, std::span<float> action) {
  const auto& arm = AsInsertion(env);
  const auto& targets = arm.joint_targets();
  const envs::Pose planned = ik_.Forward(targets);
  envs::Pose waypoint = goal_;
  if (phase_ != Phase::kInsert) waypoint.pos[2] += options_.approach_height;
  double dist = 0.0;
  for (int i = 0; i < 3; ++i) dist += std::pow(waypoint.pos[i] - planned.pos[i], 2);
  dist = std::sqrt(dist);
  const double angle = QuatAngle(planned.quat, goal_.quat);
  if (phase_ == Phase::kApproach && dist < 0.01) phase_ = Phase::kAlign;
  if (phase_ == Phase::kAlign && dist < 1e-3 && angle < options_.align_tolerance) {
    phase_ = Phase::kInsert;
    waypoint.pos[2] -= options_.approach_height;
    dist = 0.0;
    for (int i = 0; i < 3; ++i) dist += std::pow(waypoint.pos[i] - planned.pos[i], 2);
    dist = std::sqrt(dist);
  }
  envs::Pose carrot;
  const double scale = dist > options_.max_linear_step ? options_.max_linear_step / dist : 1.0;
  for (int i = 0; i < 3; ++i) carrot.pos[i] = planned.pos[i] + scale * (waypoint.pos[i] - planned.pos[i]);
  carrot.quat = RotateTowards(planned.quat, goal_.quat, options_.max_angular_step);
  const IkResult solved = ik_.Solve(carrot, targets);
  arm.ActionTowards(solved.q, action);
}

}  // namespace apprentice::demo_tools
