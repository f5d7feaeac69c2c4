// DDPGfD-style insertion with a 7-DoF arm (models/peg_insertion.xml, models/clip_insertion.xml):
// bring the held tool's tip (site "tool_tip") to the bottom of the fixture's opening (site
// "goal"), which only fits when the tool is aligned (the clip also in yaw).
//
// Action (7, in [-1, 1]): joint-target increments. Each step the servo target of joint i moves
// by action[i] × max_target_step (rad, default 0.03, i.e. 1.5 rad/s at 50 Hz) and is clamped to
// the joint range; position servos track the targets. A demonstrator that has joint positions q*
// (from IK on GoalPose()) gets its action from ActionTowards(q*).
//
// Observation (26): q (7), q̇ (7), tip position (3), tip − goal (3), tool x axis (3), tool z axis
// (3), all in world coordinates.
// Success: ‖tip − goal‖ ≤ success_tolerance (default 0.01 m); it terminates the episode unless
// terminate_on_success is false. Sparse reward: 1 on a success step, else 0. Shaped reward
// (reward of the -shaped tasks, dense_reward of all): −‖tip − goal‖ − 0.05·alignment error + 1
// on success, where alignment error = 1 − z·z_goal (+ 1 − |x·x_goal| for the clip).
// Reset: the "home" keyframe (tool down above the fixture) + U(±joint_noise) on each joint; the
// fixture (a mocap body) moves by U(±goal_noise) in x and y. 250 steps. Two variants of each task
// span a range of exploration difficulty (the DDPGfD paper's four insertion tasks):
//   standard (peg-insertion, clip-insertion):        joint ±0.02 rad, fixture ±0.02 m
//   hard (peg-insertion-hard, clip-insertion-hard): joint ±0.10 rad, fixture ±0.06 m
// The hard variants start the tool further from a hole that can sit anywhere in a 12 cm square.
// goal_yaw_noise (default 0) also turns the fixture by U(±goal_yaw_noise) about the vertical; the
// observation does not carry the goal's orientation, so beyond the clip's play in its slot
// (about ±0.17 rad) the clip task is no longer fully observable.
// Needs joints j1..j7 driven by actuators 0..6 in that order, sites tool_tip and goal, and a
// mocap body "fixture".
#pragma once

#include <array>
#include <memory>
#include <span>

#include "core/common/config.h"
#include "core/envs/mujoco_env.h"

namespace apprentice::envs {

// A pose in world coordinates; quat is MuJoCo's (w, x, y, z).
struct Pose {
  std::array<double, 3> pos{};
  std::array<double, 4> quat{1, 0, 0, 0};
};

class InsertionEnv final : public MujocoEnv {
 public:
  enum class Kind { kPeg, kClip };
  enum class Variant { kStandard, kHard };
  static constexpr int kJoints = 7;

  // shaped selects the reward the learner sees (shaped or sparse); dense_reward is always shaped.
  InsertionEnv(Kind kind, bool shaped, const Config& config = Config(),
               Variant variant = Variant::kStandard);
  InsertionEnv(Kind kind, bool shaped, const Config& config, LoadedModel model,
               Variant variant = Variant::kStandard);
  std::unique_ptr<Env> Clone() const override;

  Pose EndEffectorPose() const;
  Pose GoalPose() const;
  double goal_distance() const;
  bool inserted() const { return goal_distance() <= tolerance_; }
  // Joint positions (rad), in j1..j7 order.
  std::array<double, kJoints> joint_positions() const;
  // Current servo targets.
  const std::array<double, kJoints>& joint_targets() const { return targets_; }
  double max_target_step() const { return max_step_; }
  // The action (7 floats) that moves the servo targets as far towards q as one step allows.
  void ActionTowards(std::span<const double> q, std::span<float> action) const;

 private:
  void ResetState(Rng& rng) override;
  StepResult Advance(std::span<const float> action) override;
  void Observe(std::span<float> obs) const override;
  double AlignmentError() const;

  Kind kind_;
  bool shaped_;
  Variant variant_;
  std::array<JointRef, kJoints> joints_;
  int tip_;
  int goal_;
  int fixture_mocap_;
  int home_key_;  // -1 when the model has no "home" keyframe
  double tolerance_;
  double max_step_;
  double joint_noise_;
  double goal_noise_;
  double goal_yaw_noise_;
  bool terminate_on_success_;
  std::array<double, kJoints> targets_{};
};

}  // namespace apprentice::envs
