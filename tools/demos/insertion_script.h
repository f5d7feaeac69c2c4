// The scripted insertion demonstrator (peg-insertion, clip-insertion and their -shaped forms).
// Waypoints, all planned on the servo targets (forward kinematics at the targets, not at the
// lagging arm), each reached by a Cartesian "carrot" that moves at most max_linear_step metres
// and max_angular_step radians per step and is converted to joint positions by ArmIk (Ceres):
//   1. approach: to approach_height above the opening, turning towards the goal orientation;
//   2. align:    hold there until the orientation error is below align_tolerance (rad) and the
//                position error below 1 mm;
//   3. insert:   straight down to the goal site (the bottom of the opening), and on.
// ActionTowards(q*) then drives the arm. The clip is symmetric under a half turn about its axis,
// so the goal orientation nearer the tool's at the start of the episode is used.
#pragma once

#include <memory>

#include "tools/demos/arm_ik.h"
#include "tools/demos/demonstrator.h"

namespace apprentice::demo_tools {

struct InsertionScriptOptions {
  double approach_height = 0.1;   // m above the goal site
  double max_linear_step = 0.005; // m per step
  double max_angular_step = 0.05; // rad per step
  double align_tolerance = 0.02;  // rad
  IkOptions ik;
};

class InsertionScript final : public Demonstrator {
 public:
  enum class Phase { kApproach, kAlign, kInsert };
  // env must be an InsertionEnv (Error(kInvalidArgument) otherwise).
  explicit InsertionScript(const envs::Env& env, const InsertionScriptOptions& options = {});
  void BeginEpisode(envs::Env& env, std::span<const float> obs) override;
  void Act(envs::Env& env, std::span<const float> obs, std::span<float> action) override;
  Phase phase() const { return phase_; }
  ArmIk& ik() { return ik_; }

 private:
  InsertionScriptOptions options_;
  ArmIk ik_;
  Phase phase_ = Phase::kApproach;
  envs::Pose goal_;
};

}  // namespace apprentice::demo_tools
