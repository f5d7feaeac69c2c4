// The insertion tasks can be solved by a scripted IK controller (so a demonstrator can exist),
// pay the sparse reward exactly on success, and expose the poses a demonstrator needs.
#include "core/envs/insertion.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "tests/envs/env_test_util.h"

namespace apprentice::envs {
namespace {

using Mat3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;

Mat3 Rotation(const Pose& pose) {
  Mat3 r;
  mju_quat2Mat(r.data(), pose.quat.data());
  return r;
}

// A scripted demonstrator: plans on the servo targets (not on the lagging arm), moving a
// Cartesian carrot at most 5 mm a step and solving one damped-least-squares IK step for it on a
// scratch mjData. Returns the results of the episode.
class IkScript {
 public:
  explicit IkScript(InsertionEnv& env) : env_(env), scratch_(mj_makeData(env.model())) {}

  // Two phases: to 0.1 m above the opening, then straight down to the goal.
  std::vector<StepResult> Insert(uint64_t seed, const Mat3* rotation_override = nullptr) {
    std::vector<float> obs(26);
    std::vector<float> action(7);
    env_.Reset(seed, obs);
    std::vector<StepResult> results;
    bool descending = false;
    for (int t = 0; t < env_.spec().max_episode_steps; ++t) {
      const Pose goal = env_.GoalPose();
      const Mat3 rot = rotation_override ? *rotation_override : Rotation(goal);
      const Eigen::Vector3d goal_pos(goal.pos[0], goal.pos[1], goal.pos[2]);
      const Eigen::Vector3d above = goal_pos + Eigen::Vector3d(0, 0, 0.1);
      const Eigen::Vector3d planned = PlannedTip();
      descending = descending || (planned - above).norm() < 1e-3;
      Eigen::Vector3d delta = (descending ? goal_pos : above) - planned;
      if (delta.norm() > 0.005) delta *= 0.005 / delta.norm();
      env_.ActionTowards(Solve(planned + delta, rot), action);
      results.push_back(env_.Step(action, obs));
      if (results.back().terminated) break;
    }
    return results;
  }

 private:
  // Forward kinematics at the servo targets.
  Eigen::Vector3d PlannedTip() {
    Load();
    const int site = mj_name2id(env_.model(), mjOBJ_SITE, "tool_tip");
    return Eigen::Vector3d(scratch_->site_xpos + 3 * site);
  }

  void Load() {
    const mjModel* m = env_.model();
    mj_copyData(scratch_.get(), m, env_.data());
    const auto& targets = env_.joint_targets();
    for (int i = 0; i < 7; ++i) scratch_->qpos[m->jnt_qposadr[i]] = targets[i];
    mj_kinematics(m, scratch_.get());
    mj_comPos(m, scratch_.get());
  }

  std::array<double, 7> Solve(const Eigen::Vector3d& target_pos, const Mat3& target_rot) {
    Load();
    const mjModel* m = env_.model();
    const int site = mj_name2id(m, mjOBJ_SITE, "tool_tip");
    std::vector<double> jacp(3 * m->nv);
    std::vector<double> jacr(3 * m->nv);
    mj_jacSite(m, scratch_.get(), jacp.data(), jacr.data(), site);
    Eigen::Matrix<double, 6, 7> jac;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 7; ++c) {
        jac(r, c) = jacp[r * m->nv + c];
        jac(3 + r, c) = jacr[r * m->nv + c];
      }
    }
    const Eigen::Map<const Mat3> rot(scratch_->site_xmat + 9 * site);
    Eigen::Matrix<double, 6, 1> err;
    err.head<3>() = target_pos - Eigen::Vector3d(scratch_->site_xpos + 3 * site);
    Eigen::Vector3d w = Eigen::Vector3d::Zero();
    for (int c = 0; c < 3; ++c) w += 0.5 * rot.col(c).cross(target_rot.col(c));
    err.tail<3>() = w;
    const Eigen::Matrix<double, 6, 6> jjt =
        jac * jac.transpose() + 1e-6 * Eigen::Matrix<double, 6, 6>::Identity();
    const Eigen::Matrix<double, 7, 1> dq = jac.transpose() * jjt.ldlt().solve(err);
    std::array<double, 7> q = env_.joint_targets();
    for (int i = 0; i < 7; ++i) q[i] += dq[i];
    return q;
  }

  InsertionEnv& env_;
  UniqueMjData scratch_;
};

TEST(InsertionTest, ScriptedIkInsertsThePegAndGetsTheSparseReward) {
  InsertionEnv env(InsertionEnv::Kind::kPeg, /*shaped=*/false);
  IkScript script(env);
  for (uint64_t seed : {1, 2}) {
    const auto results = script.Insert(seed);
    ASSERT_FALSE(results.empty());
    EXPECT_TRUE(results.back().success)
        << "seed " << seed << ": tip " << env.goal_distance() << " m from the goal";
    EXPECT_TRUE(results.back().terminated);
    EXPECT_EQ(results.back().reward, 1.0);
    for (size_t t = 0; t + 1 < results.size(); ++t) {
      EXPECT_EQ(results[t].reward, 0.0);
      EXPECT_FALSE(results[t].success);
    }
  }
}

TEST(InsertionTest, ScriptedIkInsertsTheClip) {
  InsertionEnv env(InsertionEnv::Kind::kClip, /*shaped=*/true);
  const auto results = IkScript(env).Insert(3);
  EXPECT_TRUE(results.back().success) << "tip " << env.goal_distance() << " m from the goal";
  EXPECT_GT(results.back().reward, 0.9);  // shaped: +1 on success minus a small residual
}

TEST(InsertionTest, MisalignedClipCannotReachTheSlotBottom) {
  // The same script, but with the clip turned 90° about the tool axis: the walls stop it.
  InsertionEnv env(InsertionEnv::Kind::kClip, false,
                   testing::YamlConfig("terminate_on_success: false"));
  std::vector<float> obs(26);
  env.Reset(3, obs);
  Mat3 turned = Rotation(env.GoalPose());
  const Eigen::Vector3d x = turned.col(0);
  turned.col(0) = turned.col(1);
  turned.col(1) = -x;
  const auto results = IkScript(env).Insert(3, &turned);
  for (const StepResult& r : results) EXPECT_FALSE(r.success);
  EXPECT_GT(env.goal_distance(), 0.03);
}

TEST(InsertionTest, ShapedRewardFollowsDistanceAndSparseIsZeroAway) {
  InsertionEnv shaped(InsertionEnv::Kind::kPeg, true);
  InsertionEnv sparse(InsertionEnv::Kind::kPeg, false);
  std::vector<float> obs(26);
  const std::vector<float> still(7, 0.0f);
  shaped.Reset(5, obs);
  sparse.Reset(5, obs);
  const StepResult a = shaped.Step(still, obs);
  const StepResult b = sparse.Step(still, obs);
  EXPECT_EQ(b.reward, 0.0);
  EXPECT_EQ(a.dense_reward, b.dense_reward);  // dense is the shaped reward in both
  EXPECT_EQ(a.reward, a.dense_reward);
  EXPECT_LT(a.reward, -0.1);  // starts ~0.3 m away
  EXPECT_NEAR(a.reward, -shaped.goal_distance(), 0.05);
}

TEST(InsertionTest, ObservationCarriesTipAndGoalOffset) {
  InsertionEnv env(InsertionEnv::Kind::kPeg, false);
  std::vector<float> obs(26);
  env.Reset(8, obs);
  const Pose ee = env.EndEffectorPose();
  const Pose goal = env.GoalPose();
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(obs[14 + i], ee.pos[i], 1e-6);
    EXPECT_NEAR(obs[17 + i], ee.pos[i] - goal.pos[i], 1e-6);
  }
  EXPECT_NEAR(obs[25], -1.0, 0.05);  // tool z points down at home
  const auto q = env.joint_positions();
  for (int i = 0; i < 7; ++i) EXPECT_NEAR(obs[i], q[i], 1e-6);
}

TEST(InsertionTest, GoalMovesWithTheSeedWithinTheNoise) {
  InsertionEnv env(InsertionEnv::Kind::kPeg, false);
  std::vector<float> obs(26);
  env.Reset(1, obs);
  const Pose a = env.GoalPose();
  env.Reset(2, obs);
  const Pose b = env.GoalPose();
  EXPECT_NE(a.pos[0], b.pos[0]);
  EXPECT_NEAR(a.pos[0], 0.45, 0.02);
  EXPECT_NEAR(a.pos[1], 0.0, 0.02);
  EXPECT_NEAR(a.pos[2], 0.04, 1e-9);
}

TEST(InsertionTest, HardVariantsRandomiseWiderAndTheScriptStillInserts) {
  InsertionEnv standard(InsertionEnv::Kind::kClip, false);
  InsertionEnv hard(InsertionEnv::Kind::kClip, false, Config(), InsertionEnv::Variant::kHard);
  EXPECT_EQ(hard.spec().name, "clip-insertion-hard");
  std::vector<float> obs(26);
  standard.Reset(1, obs);
  const Pose centre = standard.GoalPose();
  double widest = 0;
  for (uint64_t seed = 1; seed <= 30; ++seed) {
    hard.Reset(seed, obs);
    const Pose goal = hard.GoalPose();
    for (int k = 0; k < 2; ++k) {
      // The standard task's fixture is itself shifted by up to 0.02 m from the model's position.
      EXPECT_LE(std::abs(goal.pos[k] - centre.pos[k]), 0.02 + 0.06 + 1e-9);
    }
    widest = std::max(widest, std::abs(goal.pos[0] - centre.pos[0]));
    for (int k = 0; k < 4; ++k)
      EXPECT_NEAR(goal.quat[k], centre.quat[k], 1e-9) << "no yaw by default";
  }
  EXPECT_GT(widest, 0.04) << "the hard variant's hole stays within the standard range";

  // goal_yaw_noise turns the fixture about the vertical, within its range.
  InsertionEnv turned(InsertionEnv::Kind::kClip, false,
                      Config::FromString("goal_yaw_noise: 0.3\n", "test.yaml"),
                      InsertionEnv::Variant::kHard);
  double widest_yaw = 0;
  for (uint64_t seed = 1; seed <= 30; ++seed) {
    turned.Reset(seed, obs);
    const Pose goal = turned.GoalPose();
    const double dot = std::abs(goal.quat[0] * centre.quat[0] + goal.quat[1] * centre.quat[1] +
                                goal.quat[2] * centre.quat[2] + goal.quat[3] * centre.quat[3]);
    const double angle = 2 * std::acos(std::min(1.0, dot));
    EXPECT_LE(angle, 0.3 + 1e-6) << "seed " << seed;
    widest_yaw = std::max(widest_yaw, angle);
  }
  EXPECT_GT(widest_yaw, 0.15) << "goal_yaw_noise never turns the slot";

  InsertionEnv peg(InsertionEnv::Kind::kPeg, false, Config(), InsertionEnv::Variant::kHard);
  EXPECT_EQ(peg.spec().name, "peg-insertion-hard");
  IkScript script(peg);
  for (uint64_t seed : {1, 2, 3}) {
    const auto results = script.Insert(seed);
    ASSERT_FALSE(results.empty());
    EXPECT_TRUE(results.back().success)
        << "seed " << seed << ": tip " << peg.goal_distance() << " m from the goal";
  }
}

}  // namespace
}  // namespace apprentice::envs
