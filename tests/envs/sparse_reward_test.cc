// Each sparse wrapper fires exactly at its threshold (on a scripted task), the registered
// variants fire on the real tasks, and the dense reward always passes through.
#include "core/envs/sparse_reward.h"

#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "core/envs/hopper.h"
#include "core/envs/inverted_double_pendulum.h"
#include "core/envs/mountain_car.h"
#include "core/envs/reacher.h"
#include "core/envs/registry.h"
#include "tests/envs/env_test_util.h"

namespace apprentice::envs {
namespace {

// A task whose probed value follows a script: value() is script[t] after step t (script[0]
// after reset); the dense reward is 10·t so pass-through is visible.
class ScriptedEnv final : public Env {
 public:
  explicit ScriptedEnv(std::vector<double> script) : script_(std::move(script)) {
    spec_ = {"scripted", 1, 1, {-1}, {1}, 1000, false, 0};
  }
  const EnvSpec& spec() const override { return spec_; }
  void Reset(uint64_t, std::span<float> obs) override {
    t_ = 0;
    obs[0] = 0;
  }
  StepResult Step(std::span<const float>, std::span<float> obs) override {
    ++t_;
    obs[0] = static_cast<float>(t_);
    StepResult r;
    r.reward = r.dense_reward = 10.0 * t_;
    return r;
  }
  int elapsed_steps() const override { return t_; }
  std::unique_ptr<Env> Clone() const override { return std::make_unique<ScriptedEnv>(script_); }
  double value() const { return script_[t_]; }

 private:
  EnvSpec spec_;
  std::vector<double> script_;
  int t_ = 0;
};

double Value(const Env& env) { return static_cast<const ScriptedEnv&>(env).value(); }

// Rewards of len(script) − 1 steps after a reset.
std::vector<double> SparseRewards(Env& env, int steps, std::vector<StepResult>* results = nullptr) {
  std::vector<float> obs(1);
  std::vector<float> action(1, 0.0f);
  env.Reset(0, obs);
  std::vector<double> rewards;
  for (int t = 0; t < steps; ++t) {
    const StepResult r = env.Step(action, obs);
    EXPECT_EQ(r.dense_reward, 10.0 * (t + 1)) << "dense reward must pass through";
    rewards.push_back(r.reward);
    if (results != nullptr) results->push_back(r);
  }
  return rewards;
}

TEST(GoalSparseTest, FiresAfterTheConsecutiveStepsWithinThreshold) {
  // Within 0.01 on steps 2, 3, 4 (broken at 5), then 6..10: the 5th consecutive is step 10.
  GoalSparse env(std::make_unique<ScriptedEnv>(std::vector<double>{1, 0.5, 0.01, 0.005, 0.0, 0.0101,
                                                                   0.01, 0.01, 0.0, 0.0, 0.01, 1}),
                 Value, 0.01, 5, "goal");
  std::vector<StepResult> results;
  const auto r = SparseRewards(env, 10, &results);
  EXPECT_EQ(r, (std::vector<double>{0, 0, 0, 0, 0, 0, 0, 0, 0, 1}));
  for (int t = 0; t < 9; ++t) EXPECT_FALSE(results[t].terminated || results[t].success);
  EXPECT_TRUE(results[9].terminated);
  EXPECT_TRUE(results[9].success);
  EXPECT_EQ(env.spec().name, "goal");
}

TEST(StayUpSparseTest, PaysOnceOnTheStepTheCountIsReached) {
  std::vector<double> script(12, 1.0);
  script[3] = 0.0;  // falls at step 3: the count restarts at step 4
  StayUpSparse env(std::make_unique<ScriptedEnv>(script), Value, 5, "stay");
  std::vector<StepResult> results;
  const auto r = SparseRewards(env, 11, &results);
  EXPECT_EQ(r, (std::vector<double>{0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0}));
  EXPECT_FALSE(results[6].success);
  EXPECT_TRUE(results[7].success);
  EXPECT_TRUE(results[10].success);  // stays a success
  EXPECT_FALSE(results[7].terminated);
}

TEST(ProgressSparseTest, PaysEachMarkOnceRelativeToTheResetPosition) {
  // Reset at x = 0.3, k = 1: marks at 1.3, 2.3, 3.3, ...
  ProgressSparse env(std::make_unique<ScriptedEnv>(
                         std::vector<double>{0.3, 0.8, 1.2999, 1.3, 1.5, 1.0, 1.4, 2.3, 4.4, 4.5}),
                     Value, 1.0, "progress");
  const auto r = SparseRewards(env, 9);
  // Step 8 passes 3.3 and 4.3 at once: two marks.
  EXPECT_EQ(r, (std::vector<double>{0, 0, 1, 0, 0, 0, 1, 2, 0}));
  EXPECT_DOUBLE_EQ(env.next_mark(), 5.3);
}

TEST(ThresholdSparseTest, PaysWhileStrictlyAboveTheThreshold) {
  ThresholdSparse env(
      std::make_unique<ScriptedEnv>(std::vector<double>{1, 0.95, 0.89, 0.8901, 0.5, 1.0}), Value,
      0.89, "threshold");
  EXPECT_EQ(SparseRewards(env, 5), (std::vector<double>{1, 0, 1, 0, 1}));
}

TEST(SparseVariantsTest, DenseRewardMatchesThePlainTask) {
  for (const auto& [sparse, dense] :
       {std::pair{"hopper-sparse3", "hopper"}, std::pair{"halfcheetah-sparse3", "halfcheetah"},
        std::pair{"inverted-double-pendulum-sparse4", "inverted-double-pendulum"},
        std::pair{"reacher-sparse1", "reacher"}, std::pair{"cartpole-sparse2", "cartpole"},
        std::pair{"mountaincar-sparse1", "mountaincar"},
        std::pair{"inverted-pendulum-sparse2", "inverted-pendulum"}}) {
    SCOPED_TRACE(sparse);
    auto a = MakeEnv(sparse);
    auto b = MakeEnv(dense);
    const auto ta = testing::Rollout(*a, 9, 200);
    const auto tb = testing::Rollout(*b, 9, 200);
    ASSERT_EQ(ta.size(), tb.size());
    for (size_t t = 1; t < ta.size(); ++t) {
      ASSERT_EQ(ta[t].obs, tb[t].obs);
      ASSERT_EQ(ta[t].result.dense_reward, tb[t].result.reward);
    }
  }
}

TEST(SparseVariantsTest, HopperSparse3PaysWhenTheTorsoPassesOneUnit) {
  auto env = MakeEnv("hopper-sparse3");
  auto& hopper = static_cast<Hopper&>(static_cast<SparseRewardEnv&>(*env).inner());
  std::vector<float> obs(11);
  env->Reset(4, obs);
  const double x0 = hopper.forward_position();
  // Glide forward at 10 m/s, 0.08 m a step, starting 0.95 past the reset position.
  std::vector<double> qpos(hopper.data()->qpos, hopper.data()->qpos + 6);
  std::vector<double> qvel(6, 0.0);
  qpos[0] = x0 + 0.95;
  qvel[0] = 10.0;
  hopper.SetState(qpos, qvel);
  const std::vector<float> zero(3, 0.0f);
  EXPECT_EQ(env->Step(zero, obs).reward, 1.0);
  EXPECT_EQ(env->Step(zero, obs).reward, 0.0);
}

TEST(SparseVariantsTest, HalfCheetahSparse3UsesFifteenUnitsAndSparseKOverrides) {
  for (const auto& [yaml, k] : {std::pair{"{}", 15.0}, std::pair{"sparse_k: 2.5", 2.5}}) {
    auto env = MakeEnv("halfcheetah-sparse3", testing::YamlConfig(yaml));
    std::vector<float> obs(17);
    env->Reset(4, obs);
    const auto& wrapper = static_cast<const ProgressSparse&>(*env);
    const auto& cheetah = static_cast<const PlanarLocomotionEnv&>(wrapper.inner());
    EXPECT_DOUBLE_EQ(wrapper.next_mark(), cheetah.forward_position() + k);
  }
}

TEST(SparseVariantsTest, ReacherSparse1EndsAfterFiveStepsOnTarget) {
  auto env = MakeEnv("reacher-sparse1");
  auto& reacher = static_cast<Reacher&>(static_cast<SparseRewardEnv&>(*env).inner());
  std::vector<float> obs(10);
  env->Reset(0, obs);
  // Fingertip on the target, at rest (arm straight along x: fingertip at (0.21, 0)).
  reacher.SetState(std::vector<double>{0, 0, 0.21, 0.0}, std::vector<double>{0, 0, 0, 0});
  const std::vector<float> zero(2, 0.0f);
  for (int t = 0; t < 4; ++t) {
    const StepResult r = env->Step(zero, obs);
    EXPECT_EQ(r.reward, 0.0);
    EXPECT_FALSE(r.terminated);
  }
  const StepResult r = env->Step(zero, obs);
  EXPECT_EQ(r.reward, 1.0);
  EXPECT_TRUE(r.terminated);
  EXPECT_TRUE(r.success);
}

TEST(SparseVariantsTest, MountainCarSparse1PaysOnlyAtTheGoal) {
  auto env = MakeEnv("mountaincar-sparse1");
  const auto steps = testing::Rollout(*env, 0, 200);
  for (size_t t = 1; t < steps.size(); ++t) {
    EXPECT_EQ(steps[t].result.reward, 0.0);  // random play does not reach the goal
    EXPECT_EQ(steps[t].result.dense_reward, -1.0);
  }
  auto& car = static_cast<MountainCar&>(static_cast<SparseRewardEnv&>(*env).inner());
  std::vector<float> obs(2);
  env->Reset(0, obs);
  car.SetState(0.49, 0.02);
  const StepResult r = env->Step(std::vector<float>{1.0f}, obs);
  EXPECT_EQ(r.reward, 1.0);
  EXPECT_EQ(r.dense_reward, -1.0);
  EXPECT_TRUE(r.terminated);
}

TEST(SparseVariantsTest, CartPoleSparse2PaysAfterTheConfiguredStepsUp) {
  auto env = MakeEnv("cartpole-sparse2", testing::YamlConfig("sparse_steps: 4"));
  const auto steps = testing::Rollout(*env, 0, 10);
  ASSERT_GE(steps.size(), 6u);  // random pushes need more than 5 steps to drop the pole
  EXPECT_EQ(steps[3].result.reward, 0.0);
  EXPECT_EQ(steps[4].result.reward, 1.0);
  EXPECT_EQ(steps[5].result.reward, 0.0);
  EXPECT_EQ(steps[4].result.dense_reward, 1.0);
}

TEST(SparseVariantsTest, InvertedPendulumSparse2PaysOnceAfterTheConfiguredStepsUp) {
  auto env = MakeEnv("inverted-pendulum-sparse2", testing::YamlConfig("sparse_steps: 3"));
  std::vector<float> obs(4), zero(1, 0.0f);
  env->Reset(0, obs);
  std::vector<double> rewards;
  for (int t = 0; t < 6; ++t) {  // zero force keeps the pole up for far more than 6 steps
    const auto r = env->Step(zero, obs);
    ASSERT_FALSE(r.terminated);
    rewards.push_back(r.reward);
    EXPECT_EQ(r.dense_reward, 1.0);
  }
  EXPECT_EQ(rewards, (std::vector<double>{0, 0, 1, 0, 0, 0}));
}

TEST(SparseVariantsTest, DoublePendulumSparse4FollowsCosTheta1) {
  auto env = MakeEnv("inverted-double-pendulum-sparse4");
  auto& pendulum =
      static_cast<InvertedDoublePendulum&>(static_cast<SparseRewardEnv&>(*env).inner());
  std::vector<float> obs(9);
  env->Reset(0, obs);
  pendulum.SetState(std::vector<double>{0, 0, 0}, std::vector<double>{0, 0, 0});
  StepResult r = env->Step(std::vector<float>{0}, obs);
  EXPECT_EQ(r.reward, 1.0);
  EXPECT_NEAR(r.dense_reward, 9.36, 1e-4);
  pendulum.SetState(std::vector<double>{0, 0.5, -0.5},
                    std::vector<double>{0, 0, 0});  // cos 0.5 < 0.89
  r = env->Step(std::vector<float>{0}, obs);
  EXPECT_EQ(r.reward, 0.0);
}

TEST(SparseVariantsTest, ClonesKeepTheRule) {
  auto env = MakeEnv("reacher-sparse1");
  auto clone = env->Clone();
  EXPECT_EQ(clone->spec().name, "reacher-sparse1");
  const auto ta = testing::Rollout(*env, 3, 50);
  const auto tb = testing::Rollout(*clone, 3, 50);
  ASSERT_EQ(ta.size(), tb.size());
  for (size_t t = 0; t < ta.size(); ++t) EXPECT_EQ(ta[t].obs, tb[t].obs);
}

}  // namespace
}  // namespace apprentice::envs
