// The scripted demonstrators: Ceres IK reaches pose targets within a stated tolerance and keeps
// to the joint limits; the IK insertion script succeeds in ≥ 90% of seeded episodes (peg and
// clip); the humanoid's balance LQR holds it up where zero torques let it fall, and action noise
// topples it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "core/common/error.h"
#include "core/envs/insertion.h"
#include "core/envs/registry.h"
#include "tools/demos/arm_ik.h"
#include "tools/demos/balance_lqr.h"
#include "tools/demos/demonstrator.h"
#include "tools/demos/insertion_script.h"

namespace apprentice::demo_tools {
namespace {

// Stated tolerances of the IK solver on reachable targets.
constexpr double kPositionTolerance = 1e-3;     // m
constexpr double kOrientationTolerance = 1e-2;  // rad

TEST(ArmIkTest, ReachesReachablePosesWithinTolerance) {
  envs::InsertionEnv env(envs::InsertionEnv::Kind::kPeg, false);
  std::vector<float> obs(26);
  env.Reset(1, obs);
  ArmIk ik(env.model());
  const auto home = env.joint_positions();
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> offset(-0.4, 0.4);
  int solved = 0;
  constexpr int kTargets = 30;
  for (int k = 0; k < kTargets; ++k) {
    // A reachable target: forward kinematics of a posture up to 0.4 rad from home (in range).
    std::array<double, 7> q_target = home;
    for (int i = 0; i < 7; ++i) {
      q_target[i] = std::clamp(home[i] + offset(rng), ik.range(i)[0], ik.range(i)[1]);
    }
    const envs::Pose target = ik.Forward(q_target);
    const IkResult r = ik.Solve(target, home);
    for (int i = 0; i < 7; ++i) {
      EXPECT_GE(r.q[i], ik.range(i)[0] - 1e-12);
      EXPECT_LE(r.q[i], ik.range(i)[1] + 1e-12);
    }
    // The reported errors are the true ones.
    const envs::Pose reached = ik.Forward(r.q);
    EXPECT_NEAR(std::hypot(reached.pos[0] - target.pos[0], reached.pos[1] - target.pos[1],
                           reached.pos[2] - target.pos[2]),
                r.position_error, 1e-9);
    if (r.position_error <= kPositionTolerance && r.orientation_error <= kOrientationTolerance)
      ++solved;
  }
  EXPECT_GE(solved, kTargets - 1) << "targets solved within " << kPositionTolerance << " m and "
                                  << kOrientationTolerance << " rad";
}

TEST(ArmIkTest, JointLimitsAreBounds) {
  // A target far out of reach: the solution stays inside the joint ranges and reports its error.
  envs::InsertionEnv env(envs::InsertionEnv::Kind::kPeg, false);
  std::vector<float> obs(26);
  env.Reset(1, obs);
  ArmIk ik(env.model());
  envs::Pose far = env.EndEffectorPose();
  far.pos = {3.0, 0.0, 0.5};
  const IkResult r = ik.Solve(far, env.joint_positions());
  for (int i = 0; i < 7; ++i) {
    EXPECT_GE(r.q[i], ik.range(i)[0] - 1e-12);
    EXPECT_LE(r.q[i], ik.range(i)[1] + 1e-12);
  }
  EXPECT_GT(r.position_error, 1.0);
}

double SuccessRate(const char* task, double noise, int episodes) {
  auto env = envs::MakeEnv(task);
  InsertionScript script(*env);
  RecordOptions options;
  options.episodes = episodes;
  options.seed = 11;
  options.action_noise = noise;
  std::vector<EpisodeSummary> summaries;
  Record(*env, script, options, "test", &summaries);
  int ok = 0;
  for (const auto& s : summaries) ok += s.success && s.terminated && s.sparse_return == 1.0;
  return static_cast<double>(ok) / episodes;
}

TEST(InsertionScriptTest, PegInsertionSucceedsInNineOfTenEpisodes) {
  EXPECT_GE(SuccessRate("peg-insertion", 0.0, 10), 0.9);
}

TEST(InsertionScriptTest, ClipInsertionSucceedsInNineOfTenEpisodes) {
  EXPECT_GE(SuccessRate("clip-insertion", 0.0, 10), 0.9);
}

TEST(InsertionScriptTest, NoisyDemonstrationsStillMostlySucceed) {
  // The shipped peg demos use noise 0.1; the script corrects from the servo targets, but noise
  // can misalign the peg at the opening, so not every episode succeeds.
  EXPECT_GE(SuccessRate("peg-insertion", 0.1, 5), 0.6);
}

// Mean episode length of demonstrator on humanoid-sparse3 over seeds 1..episodes at action noise σ.
double MeanHumanoidSteps(Demonstrator& demonstrator, double noise, int episodes,
                         std::vector<EpisodeSummary>* summaries) {
  auto env = envs::MakeEnv("humanoid-sparse3");
  RecordOptions options;
  options.episodes = episodes;
  options.seed = 1;
  options.action_noise = noise;
  Record(*env, demonstrator, options, "test", summaries);
  double steps = 0.0;
  for (const auto& s : *summaries) steps += s.steps;
  return steps / episodes;
}

class ZeroTorque final : public Demonstrator {
 public:
  void Act(envs::Env&, std::span<const float>, std::span<float> action) override {
    std::fill(action.begin(), action.end(), 0.0f);
  }
};

TEST(BalanceLqrTest, HoldsTheHumanoidUpWhereZeroTorquesFall) {
  auto env = envs::MakeEnv("humanoid-sparse3");
  BalanceLqr lqr(*env);
  for (double u : lqr.equilibrium_control())
    EXPECT_LE(std::abs(u), 0.4) << "the holding torques fit the action box";
  EXPECT_TRUE(lqr.gain().allFinite());
  std::vector<EpisodeSummary> held, limp;
  MeanHumanoidSteps(lqr, 0.0, 5, &held);
  ZeroTorque zero;
  MeanHumanoidSteps(zero, 0.0, 5, &limp);
  int stood = 0;
  for (const auto& s : held) stood += s.steps == 1000 && s.truncated;
  EXPECT_GE(stood, 4) << "noiseless episodes that stand the whole 1000 steps";
  for (const auto& s : limp) EXPECT_LT(s.steps, 200) << "a limp humanoid falls";
  // Standing still: the alive bonus (5 per step) less small control and contact costs.
  for (const auto& s : held) {
    if (s.steps == 1000) {
      EXPECT_GT(s.dense_return, 4.5 * s.steps);
    }
  }
}

TEST(BalanceLqrTest, ActionNoiseTopplesIt) {
  auto env = envs::MakeEnv("humanoid-sparse3");
  BalanceLqr lqr(*env);
  std::vector<EpisodeSummary> clean, noisy;
  const double clean_steps = MeanHumanoidSteps(lqr, 0.0, 4, &clean);
  const double noisy_steps = MeanHumanoidSteps(lqr, 0.5, 4, &noisy);
  EXPECT_LT(noisy_steps, 0.5 * clean_steps);
  for (const auto& s : noisy) EXPECT_TRUE(s.terminated);
}

TEST(BalanceLqrTest, RefusesOtherTasks) {
  auto env = envs::MakeEnv("hopper");
  EXPECT_THROW(BalanceLqr lqr(*env), Error);
}

}  // namespace
}  // namespace apprentice::demo_tools
