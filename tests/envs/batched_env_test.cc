// BatchedEnv equals K single envs stepped separately, with and without worker threads, and
// auto-reset keeps the final observation apart from the reset one.
#include "core/envs/batched_env.h"

#include <gtest/gtest.h>

#include <vector>

#include "core/common/error.h"
#include "core/envs/mujoco_env.h"
#include "core/envs/registry.h"
#include "tests/envs/env_test_util.h"

namespace apprentice::envs {
namespace {

// Steps a BatchedEnv of task and K separately-made envs with the same actions, comparing
// everything; episodes are kept short so auto-resets happen several times.
void ExpectBatchMatchesSingles(const char* task, int k, int threads) {
  SCOPED_TRACE(std::string(task) + " threads=" + std::to_string(threads));
  const Config config = testing::YamlConfig("max_episode_steps: 23");
  BatchedEnv batch(task, config, k, threads);
  std::vector<std::unique_ptr<Env>> singles;
  const EnvSpec& spec = batch.spec();
  const size_t od = spec.obs_dim;
  std::vector<std::vector<float>> obs(k, std::vector<float>(od));
  std::vector<uint64_t> episode(k, 0);
  const uint64_t seed = 77;
  batch.Reset(seed);
  for (int i = 0; i < k; ++i) {
    singles.push_back(MakeEnv(task, config));
    singles[i]->Reset(BatchedEnv::EpisodeSeed(seed, i, 0), obs[i]);
    ASSERT_EQ(std::vector<float>(batch.observations().begin() + i * od,
                                 batch.observations().begin() + (i + 1) * od),
              obs[i]);
  }
  Rng rng(5);
  std::vector<float> actions(k * spec.act_dim);
  int resets = 0;
  for (int t = 0; t < 120; ++t) {
    for (float& a : actions) a = static_cast<float>(rng.Uniform(-1, 1));
    batch.Step(actions);
    for (int i = 0; i < k; ++i) {
      const StepResult r = singles[i]->Step(
          std::span<const float>(actions).subspan(i * spec.act_dim, spec.act_dim), obs[i]);
      const StepResult& b = batch.results()[i];
      ASSERT_EQ(b.reward, r.reward) << "env " << i << " step " << t;
      ASSERT_EQ(b.dense_reward, r.dense_reward);
      ASSERT_EQ(b.terminated, r.terminated);
      ASSERT_EQ(b.truncated, r.truncated);
      if (r.terminated || r.truncated) {
        // The final observation is the single env's last one; the row holds the reset one.
        ASSERT_EQ(std::vector<float>(batch.final_observations().begin() + i * od,
                                     batch.final_observations().begin() + (i + 1) * od),
                  obs[i]);
        singles[i]->Reset(BatchedEnv::EpisodeSeed(seed, i, ++episode[i]), obs[i]);
        ++resets;
      }
      ASSERT_EQ(std::vector<float>(batch.observations().begin() + i * od,
                                   batch.observations().begin() + (i + 1) * od),
                obs[i])
          << "env " << i << " step " << t;
    }
  }
  EXPECT_GE(resets, k * 4);  // 120 steps with a limit of 23: at least 5 episodes each
}

TEST(BatchedEnvTest, MatchesSingleEnvsWithoutThreads) {
  ExpectBatchMatchesSingles("hopper", 4, 1);
  ExpectBatchMatchesSingles("cartpole-sparse2", 3, 1);
}

TEST(BatchedEnvTest, MatchesSingleEnvsWithWorkerThreads) {
  ExpectBatchMatchesSingles("hopper", 5, 3);
  ExpectBatchMatchesSingles("walker2d", 7, 2);
  ExpectBatchMatchesSingles("reacher-sparse1", 4, 4);
}

TEST(BatchedEnvTest, AutoResetKeepsTheFinalObservationSeparately) {
  BatchedEnv batch("halfcheetah", testing::YamlConfig("max_episode_steps: 3"), 2);
  batch.Reset(1);
  const std::vector<float> first(batch.observations().begin(), batch.observations().end());
  std::vector<float> actions(2 * 6, 0.3f);
  batch.Step(actions);
  batch.Step(actions);
  const std::vector<float> before_last(batch.observations().begin(), batch.observations().end());
  batch.Step(actions);
  ASSERT_TRUE(batch.results()[0].truncated);
  ASSERT_FALSE(batch.results()[0].terminated);
  const std::vector<float> final_obs(batch.final_observations().begin(),
                                     batch.final_observations().end());
  const std::vector<float> now(batch.observations().begin(), batch.observations().end());
  EXPECT_NE(final_obs, now);          // the ended episode's last state ...
  EXPECT_NE(final_obs, before_last);  // ... is one step on from the previous one
  EXPECT_NE(now, first);              // and the new episode has a fresh seed
  EXPECT_EQ(batch.env(0).elapsed_steps(), 0);
}

TEST(BatchedEnvTest, EnvsShareOneModel) {
  BatchedEnv batch("hopper", Config(), 3);
  const auto* a = dynamic_cast<MujocoEnv*>(&batch.env(0));
  const auto* b = dynamic_cast<MujocoEnv*>(&batch.env(2));
  ASSERT_NE(a, nullptr);
  EXPECT_EQ(a->model(), b->model());
  EXPECT_NE(a->data(), b->data());
}

TEST(BatchedEnvTest, RejectsAWrongActionMatrix) {
  BatchedEnv batch("hopper", Config(), 2, 2);
  batch.Reset(0);
  std::vector<float> actions(5);
  EXPECT_THROW(batch.Step(actions), Error);
}

}  // namespace
}  // namespace apprentice::envs
