// Learning tests, in process (no DDS) for speed: PPO improves dense CartPole; POfD learns sparse
// CartPole (TYPE2: +1 once the pole stayed up 200 steps) from ONE demonstration where PPO alone,
// with the same seed, budget and hyperparameters, does not.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <numeric>
#include <string>
#include <vector>

#include "core/demos/writer.h"
#include "learner/pofd/iteration.h"
#include "tests/common/subprocess.h"
#include "tests/pofd/demo_util.h"

namespace apprentice::learner::pofd {
namespace {

struct RunResult {
  double eval_before = 0, eval_after = 0, seconds = 0;
  double last_expert_accuracy = 0, last_policy_accuracy = 0;
  std::vector<double> sparse, dense;  // per iteration, over its finished training episodes
};

RunResult Train(const Config& config, int iterations, int envs = 8) {
  const auto start = std::chrono::steady_clock::now();
  LocalRunner runner(config, envs);
  RunResult r;
  r.eval_before = runner.Evaluate(5, 777);
  for (int i = 1; i <= iterations; ++i) {
    const IterationLog log = runner.Iterate();
    EXPECT_TRUE(log.update.finite) << "iteration " << i;
    r.last_expert_accuracy = log.discriminator.expert_accuracy;
    r.last_policy_accuracy = log.discriminator.policy_accuracy;
    r.sparse.push_back(log.episodes.mean_sparse());
    r.dense.push_back(log.episodes.mean_dense());
    std::printf(
        "  %s iteration %d: %llu steps, %llu training episodes: dense return %.1f, sparse %.2f\n",
        runner.settings().algorithm.c_str(), i, static_cast<unsigned long long>(log.env_steps),
        static_cast<unsigned long long>(log.episodes.episodes), log.episodes.mean_dense(),
        log.episodes.mean_sparse());
  }
  r.eval_after = runner.Evaluate(5, 777);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

TEST(PpoLearning, ImprovesDenseCartPole) {
  const Config config = Config::FromString(
      "task: {name: cartpole}\nalgorithm: ppo\nrun: {seed: 3}\n"
      "learner: {batch_steps: 2048, gamma: 0.99, gae_lambda: 0.95, ppo: {epochs: 10, minibatch: "
      "64}}",
      "ppo-dense.yaml");
  const RunResult r = Train(config, 15);
  std::printf("ppo cartpole (dense): greedy return %.1f -> %.1f in %.1f s\n", r.eval_before,
              r.eval_after, r.seconds);
  EXPECT_GT(r.eval_after, 150.0);
  EXPECT_GT(r.eval_after, 3 * r.eval_before);
}

class PofdSparse : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / apprentice::testing::UniqueRunId("pofd-sparse");
    std::filesystem::create_directories(dir_);
    demo_path_ = (dir_ / "cartpole-one-demo.h5").string();
    // ONE imperfect demonstration (5% wrong actions) of the dense task.
    demo_ = pofd_testing::ScriptedCartPole("cartpole", 1, 0.05, 11);
    demos::WriteDataset(demo_path_, demo_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  Config RunConfig(const std::string& algorithm) const {
    return Config::FromString(
        "task: {name: cartpole-sparse2}\nalgorithm: " + algorithm +
            "\nrun: {seed: 5}\ndemos: {path: " + demo_path_ +
            "}\n"
            "learner: {batch_steps: 2048, gamma: 0.99, gae_lambda: 0.97, discriminator: local,\n"
            "          ppo: {epochs: 10, minibatch: 64}}\n"
            "discriminator: {batch_size: 256, updates_per_round: 10, min_policy_steps: 1,\n"
            "                window_steps: 2048}\n",
        algorithm + ".yaml");
  }

  std::filesystem::path dir_;
  std::string demo_path_;
  demos::DemoDataset demo_;
};

TEST_F(PofdSparse, LearnsFromOneDemonstrationWherePpoDoesNot) {
  ASSERT_EQ(demo_.Episodes().size(), 1u);
  std::printf("demonstration: %zu steps, dense return %.0f\n", demo_.size(),
              demo_.episode_returns[0]);
  ASSERT_GE(demo_.episode_returns[0], 200.0);  // it does reach the sparse reward
  const int iterations = 30;
  const RunResult ppo = Train(RunConfig("ppo"), iterations);
  const RunResult pofd = Train(RunConfig("pofd-ppo"), iterations);
  std::printf(
      "sparse cartpole, %d iterations of 2048 steps: ppo %.1f -> %.1f (%.1f s), pofd-ppo %.1f -> "
      "%.1f "
      "(%.1f s, D accuracy expert %.2f policy %.2f)\n",
      iterations, ppo.eval_before, ppo.eval_after, ppo.seconds, pofd.eval_before, pofd.eval_after,
      pofd.seconds, pofd.last_expert_accuracy, pofd.last_policy_accuracy);
  auto count_at_least = [](const std::vector<double>& v, double level) {
    return std::count_if(v.begin(), v.end(), [&](double x) { return x >= level; });
  };
  auto mean_last = [](const std::vector<double>& v, size_t k) {
    return std::accumulate(v.end() - static_cast<std::ptrdiff_t>(k), v.end(), 0.0) /
           static_cast<double>(k);
  };
  // PPO alone never sees the sparse reward: no training episode of any iteration earns it.
  EXPECT_EQ(*std::max_element(ppo.sparse.begin(), ppo.sparse.end()), 0.0);
  EXPECT_LT(mean_last(ppo.dense, 5), 100.0);
  // POfD: whole iterations in which every training episode earns it, and a greedy policy at the
  // end that stays up past the 200-step mark.
  EXPECT_GE(count_at_least(pofd.sparse, 0.9), 3);
  EXPECT_GE(pofd.eval_after, 200.0);
  EXPECT_GT(mean_last(pofd.dense, 5), 2 * mean_last(ppo.dense, 5));
}

}  // namespace
}  // namespace apprentice::learner::pofd
