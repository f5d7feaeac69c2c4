// Every registered task: dimensions, determinism, finiteness under random actions, time limits.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "core/common/error.h"
#include "core/envs/registry.h"
#include "tests/envs/env_test_util.h"

namespace apprentice::envs {
namespace {

using testing::Rollout;

struct Dims {
  const char* name;
  int obs;
  int act;
  int limit;
  float low;
  float high;
};

// The documented layouts (Gymnasium v5 for the MuJoCo tasks).
constexpr Dims kDims[] = {
    {"hopper", 11, 3, 1000, -1, 1},
    {"walker2d", 17, 6, 1000, -1, 1},
    {"halfcheetah", 17, 6, 1000, -1, 1},
    {"swimmer", 8, 2, 1000, -1, 1},
    {"inverted-pendulum", 4, 1, 1000, -3, 3},
    {"inverted-double-pendulum", 9, 1, 1000, -1, 1},
    {"reacher", 10, 2, 50, -1, 1},
    {"ant", 105, 8, 1000, -1, 1},
    {"humanoid", 348, 17, 1000, -0.4f, 0.4f},
    {"humanoid-standup", 348, 17, 1000, -0.4f, 0.4f},
    {"humanoid-sparse3", 348, 17, 1000, -0.4f, 0.4f},
    {"pusher", 23, 7, 100, -2, 2},
    {"cartpole", 4, 1, 500, -1, 1},
    {"cartpole-continuous", 4, 1, 500, -1, 1},
    {"mountaincar", 2, 1, 200, -1, 1},
    {"mountaincar-continuous", 2, 1, 999, -1, 1},
    {"hopper-sparse3", 11, 3, 1000, -1, 1},
    {"walker2d-sparse3", 17, 6, 1000, -1, 1},
    {"halfcheetah-sparse3", 17, 6, 1000, -1, 1},
    {"inverted-double-pendulum-sparse4", 9, 1, 1000, -1, 1},
    {"cartpole-sparse2", 4, 1, 500, -1, 1},
    {"inverted-pendulum-sparse2", 4, 1, 1000, -3, 3},
    {"mountaincar-sparse1", 2, 1, 200, -1, 1},
    {"reacher-sparse1", 10, 2, 50, -1, 1},
    {"peg-insertion", 26, 7, 250, -1, 1},
    {"peg-insertion-shaped", 26, 7, 250, -1, 1},
    {"clip-insertion", 26, 7, 250, -1, 1},
    {"clip-insertion-shaped", 26, 7, 250, -1, 1},
    {"peg-insertion-hard", 26, 7, 250, -1, 1},
    {"peg-insertion-hard-shaped", 26, 7, 250, -1, 1},
    {"clip-insertion-hard", 26, 7, 250, -1, 1},
    {"clip-insertion-hard-shaped", 26, 7, 250, -1, 1},
};

TEST(TasksTest, EveryRegisteredTaskHasDocumentedDimensions) {
  std::set<std::string> checked;
  for (const Dims& d : kDims) {
    SCOPED_TRACE(d.name);
    auto env = MakeEnv(d.name);
    const EnvSpec& spec = env->spec();
    EXPECT_EQ(spec.name, d.name);
    EXPECT_EQ(spec.obs_dim, d.obs);
    EXPECT_EQ(spec.act_dim, d.act);
    EXPECT_EQ(spec.max_episode_steps, d.limit);
    ASSERT_EQ(spec.act_low.size(), static_cast<size_t>(d.act));
    ASSERT_EQ(spec.act_high.size(), static_cast<size_t>(d.act));
    for (int i = 0; i < d.act; ++i) {
      EXPECT_EQ(spec.act_low[i], d.low);
      EXPECT_EQ(spec.act_high[i], d.high);
    }
    checked.insert(d.name);
  }
  // The table above must cover the whole registry.
  for (const TaskEntry& task : Tasks())
    EXPECT_TRUE(checked.count(std::string(task.name))) << task.name;
}

TEST(TasksTest, DiscreteTasksDeclareTheirChoices) {
  EXPECT_TRUE(MakeEnv("cartpole")->spec().discrete);
  EXPECT_EQ(MakeEnv("cartpole")->spec().num_actions, 2);
  EXPECT_TRUE(MakeEnv("mountaincar")->spec().discrete);
  EXPECT_EQ(MakeEnv("mountaincar")->spec().num_actions, 3);
  EXPECT_FALSE(MakeEnv("mountaincar-continuous")->spec().discrete);
  EXPECT_FALSE(MakeEnv("hopper")->spec().discrete);
}

TEST(TasksTest, DiscreteBinningRoundTrips) {
  for (int n : {2, 3, 5}) {
    for (int i = 0; i < n; ++i) EXPECT_EQ(ContinuousToDiscrete(DiscreteToContinuous(i, n), n), i);
  }
  EXPECT_EQ(ContinuousToDiscrete(-1.0f, 3), 0);
  EXPECT_EQ(ContinuousToDiscrete(-0.34f, 3), 0);
  EXPECT_EQ(ContinuousToDiscrete(0.0f, 3), 1);
  EXPECT_EQ(ContinuousToDiscrete(0.34f, 3), 2);
  EXPECT_EQ(ContinuousToDiscrete(1.0f, 3), 2);
  EXPECT_EQ(ContinuousToDiscrete(5.0f, 2), 1);
  EXPECT_EQ(ContinuousToDiscrete(-0.01f, 2), 0);
  EXPECT_EQ(ContinuousToDiscrete(std::nanf(""), 2), 0);
}

TEST(TasksTest, SameSeedGivesIdenticalTrajectory) {
  for (const TaskEntry& task : Tasks()) {
    SCOPED_TRACE(std::string(task.name));
    auto a = task.make(Config());
    auto b = task.make(Config());
    const auto ta = Rollout(*a, 42, 60);
    const auto tb = Rollout(*b, 42, 60);
    ASSERT_EQ(ta.size(), tb.size());
    for (size_t t = 0; t < ta.size(); ++t) {
      ASSERT_EQ(ta[t].obs, tb[t].obs) << "step " << t;
      ASSERT_EQ(ta[t].result.reward, tb[t].result.reward);
      ASSERT_EQ(ta[t].result.dense_reward, tb[t].result.dense_reward);
      ASSERT_EQ(ta[t].result.terminated, tb[t].result.terminated);
    }
    // Re-resetting the same object with the same seed replays the episode too.
    const auto tc = Rollout(*a, 42, 60);
    ASSERT_EQ(ta.size(), tc.size());
    for (size_t t = 0; t < ta.size(); ++t) ASSERT_EQ(ta[t].obs, tc[t].obs);
  }
}

TEST(TasksTest, DifferentSeedsGiveDifferentStarts) {
  for (const TaskEntry& task : Tasks()) {
    SCOPED_TRACE(std::string(task.name));
    auto env = task.make(Config());
    EXPECT_NE(Rollout(*env, 1, 0)[0].obs, Rollout(*env, 2, 0)[0].obs);
  }
}

TEST(TasksTest, ThousandRandomStepsStayFinite) {
  for (const TaskEntry& task : Tasks()) {
    SCOPED_TRACE(std::string(task.name));
    auto env = task.make(Config());
    const EnvSpec& spec = env->spec();
    std::vector<float> obs(spec.obs_dim);
    std::vector<float> action;
    Rng rng(3);
    env->Reset(11, obs);
    uint64_t episode = 11;
    for (int t = 0; t < 1000; ++t) {
      testing::RandomAction(spec, rng, action);
      const StepResult r = env->Step(action, obs);
      ASSERT_TRUE(std::isfinite(r.reward) && std::isfinite(r.dense_reward)) << "step " << t;
      for (float v : obs) ASSERT_TRUE(std::isfinite(v)) << "step " << t;
      if (r.terminated || r.truncated) env->Reset(++episode, obs);
    }
  }
}

TEST(TasksTest, EpisodeLimitTruncatesWithoutTerminating) {
  // HalfCheetah never terminates, so the limit is the only way out.
  auto env = MakeEnv("halfcheetah", testing::YamlConfig("max_episode_steps: 7"));
  EXPECT_EQ(env->spec().max_episode_steps, 7);
  const auto steps = Rollout(*env, 5, 100);
  ASSERT_EQ(steps.size(), 8u);
  for (size_t t = 1; t < 7; ++t) EXPECT_FALSE(steps[t].result.truncated) << t;
  EXPECT_TRUE(steps[7].result.truncated);
  EXPECT_FALSE(steps[7].result.terminated);
  EXPECT_EQ(env->elapsed_steps(), 7);
}

TEST(TasksTest, UnknownTaskNamesTheKnownOnes) {
  try {
    MakeEnv("hoper");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kConfig);
    EXPECT_NE(std::string(e.what()).find("hoper"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("hopper-sparse3"), std::string::npos);
  }
}

TEST(TasksTest, WrongBufferSizesAreRejected) {
  auto env = MakeEnv("hopper");
  std::vector<float> obs(11);
  env->Reset(0, obs);
  std::vector<float> short_action(2);
  EXPECT_THROW(env->Step(short_action, obs), Error);
  std::vector<float> short_obs(3);
  EXPECT_THROW(env->Reset(0, short_obs), Error);
}

}  // namespace
}  // namespace apprentice::envs
