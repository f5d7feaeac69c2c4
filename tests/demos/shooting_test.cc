// The shooting MPC demonstrator: balances the double pendulum far longer than zero action, keeps
// the single pendulum up, reaches the reacher's target.
#include <gtest/gtest.h>

#include <vector>

#include "core/common/error.h"
#include "core/envs/registry.h"
#include "tools/demos/demonstrator.h"
#include "tools/demos/shooting.h"

namespace apprentice::demo_tools {
namespace {

int StepsAlive(envs::Env& env, Demonstrator* demo, uint64_t seed, int max_steps) {
  std::vector<float> obs(env.spec().obs_dim), action(env.spec().act_dim, 0.0f);
  env.Reset(seed, obs);
  if (demo) demo->BeginEpisode(env, obs);
  for (int t = 0; t < max_steps; ++t) {
    if (demo) demo->Act(env, obs, action);
    const auto r = env.Step(action, obs);
    if (r.terminated) return t + 1;
  }
  return max_steps;
}

TEST(ShootingTest, BalancesTheDoublePendulumMuchLongerThanZeroAction) {
  auto env = envs::MakeEnv("inverted-double-pendulum-sparse4");
  ShootingDemonstrator mpc(*env);
  for (uint64_t seed : {1, 2}) {
    const int zero = StepsAlive(*env, nullptr, seed, 100);
    const int shooting = StepsAlive(*env, &mpc, seed, 100);
    EXPECT_GE(shooting, 3 * zero) << "seed " << seed << ": zero action " << zero << " steps";
    EXPECT_GE(shooting, 60) << "seed " << seed;
  }
}

TEST(ShootingTest, KeepsTheSinglePendulumUp) {
  auto env = envs::MakeEnv("inverted-pendulum");
  ShootingDemonstrator mpc(*env);
  EXPECT_EQ(StepsAlive(*env, &mpc, 1, 100), 100);
  EXPECT_LT(StepsAlive(*env, nullptr, 1, 100), 100);
}

TEST(ShootingTest, ReacherReachesTheTarget) {
  auto env = envs::MakeEnv("reacher-sparse1");
  ShootingDemonstrator mpc(*env);
  RecordOptions options;
  options.episodes = 3;
  std::vector<EpisodeSummary> summaries;
  Record(*env, mpc, options, "test", &summaries);
  int successes = 0;
  for (const auto& s : summaries) successes += s.success;
  EXPECT_GE(successes, 2);
}

TEST(ShootingTest, RefusesTasksItCannotShoot) {
  auto env = envs::MakeEnv("cartpole");
  EXPECT_THROW(ShootingDemonstrator{*env}, Error);
}

}  // namespace
}  // namespace apprentice::demo_tools
