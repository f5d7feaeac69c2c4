// The arithmetic of replay shards (core/replay/shards.h): names and partitions, the multinomial
// split of a batch by priority mass, importance weights against the union, row copies; and that
// split + per-shard sampling draws items with their probability in the union.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <random>

#include "core/common/error.h"
#include "core/replay/shards.h"

namespace apprentice::replay {
namespace {

TEST(ShardNames, OneShardIsTodaysRun) {
  EXPECT_EQ(ShardPartition("run-a", 0, 1), "run-a");
  EXPECT_EQ(ShardSenderId("replay", 0, 1), "replay");
  EXPECT_EQ(ShardCheckpointPath("runs/a/checkpoints/replay.ckpt", 0, 1),
            "runs/a/checkpoints/replay.ckpt");
  EXPECT_TRUE(ShardServerPartitions("run-a", 0, 1).empty());
  EXPECT_EQ(ShardOfActor(5, 1), 0);
}

TEST(ShardNames, SeveralShards) {
  EXPECT_EQ(ShardPartition("run-a", 1, 3), "run-a/replay-1");
  EXPECT_EQ(ShardSenderId("replay", 2, 3), "replay-2");
  EXPECT_EQ(ShardCheckpointPath("runs/a/checkpoints/replay.ckpt", 1, 3),
            "runs/a/checkpoints/replay-1.ckpt");
  EXPECT_EQ(ShardCheckpointPath("", 1, 3), "");
  EXPECT_EQ(ShardOfActor(0, 3), 0);
  EXPECT_EQ(ShardOfActor(4, 3), 1);
  const auto parts = ShardServerPartitions("run-a", 2, 3);
  ASSERT_EQ(parts.size(), ShardTopics().size());
  for (const auto& [topic, p] : parts) EXPECT_EQ(p, std::vector<std::string>{"run-a/replay-2"});
}

TEST(SplitByMass, CountsAddUpAndFollowTheMasses) {
  std::mt19937_64 rng(7);
  const std::vector<double> masses = {3.0, 0.0, 1.0};
  const int draws = 20000;
  const uint32_t batch = 128;
  double sum0 = 0, sq0 = 0;
  for (int i = 0; i < draws; ++i) {
    const std::vector<uint32_t> c = SplitByMass(masses, batch, rng);
    ASSERT_EQ(c.size(), 3u);
    ASSERT_EQ(c[0] + c[1] + c[2], batch);
    ASSERT_EQ(c[1], 0u);  // no mass, no rows
    sum0 += c[0];
    sq0 += static_cast<double>(c[0]) * c[0];
  }
  const double mean = sum0 / draws, var = sq0 / draws - mean * mean;
  // Binomial(128, 0.75): mean 96 (standard error 0.04), variance 24 (a multinomial, not a
  // deterministic proportional split, which would have variance 0).
  EXPECT_NEAR(mean, 96.0, 0.3);
  EXPECT_NEAR(var, 24.0, 2.5);
}

TEST(SplitByMass, RejectsBadMasses) {
  std::mt19937_64 rng(1);
  EXPECT_THROW(SplitByMass({0.0, 0.0}, 8, rng), Error);
  EXPECT_THROW(SplitByMass({1.0, -1.0}, 8, rng), Error);
  EXPECT_THROW(SplitByMass({1.0, NAN}, 8, rng), Error);
  EXPECT_THROW(SplitByMass({}, 8, rng), Error);
  EXPECT_EQ(SplitByMass({0.0, 2.0}, 8, rng), (std::vector<uint32_t>{0, 8}));
}

// Items of two shards; the union's distribution is w_i / Σ w. Split + per-shard sampling by
// weight must draw every item at that frequency.
TEST(SplitByMass, SplitThenShardSamplingIsTheUnionsDistribution) {
  const std::vector<std::vector<double>> shards = {{1.0, 4.0, 2.0}, {0.5, 8.0}};
  std::vector<double> masses;
  for (const auto& s : shards) masses.push_back(std::accumulate(s.begin(), s.end(), 0.0));
  const double total = masses[0] + masses[1];
  std::mt19937_64 rng(11);
  std::vector<std::vector<double>> hits = {{0, 0, 0}, {0, 0}};
  const int batches = 4000;
  const uint32_t batch = 64;
  for (int i = 0; i < batches; ++i) {
    const std::vector<uint32_t> c = SplitByMass(masses, batch, rng);
    for (size_t k = 0; k < shards.size(); ++k) {
      std::discrete_distribution<size_t> pick(shards[k].begin(), shards[k].end());
      for (uint32_t r = 0; r < c[k]; ++r) hits[k][pick(rng)] += 1;
    }
  }
  const double n = static_cast<double>(batches) * batch;
  for (size_t k = 0; k < shards.size(); ++k)
    for (size_t j = 0; j < shards[k].size(); ++j) {
      const double p = shards[k][j] / total;
      EXPECT_NEAR(hits[k][j] / n, p, 4 * std::sqrt(p * (1 - p) / n)) << k << "," << j;
    }
}

SampleBatch Rows(const std::vector<float>& weights, const std::vector<uint8_t>& demo) {
  SampleBatch b;
  b.Resize(static_cast<uint32_t>(weights.size()), 2, 1, 1, false);
  b.probabilities = weights;
  b.is_demo = demo;
  return b;
}

TEST(UnionImportanceWeights, AgainstTheMixtureByHand) {
  // Masses: all rows 10 (demos 2 of it); a quarter of the rows drawn from the demos.
  UnionMix mix{10.0, 2.0, 0.25};
  SampleBatch b = Rows({1.0f, 0.5f, 2.0f}, {1, 0, 0});
  UnionImportanceWeights(mix, 0.5, &b);
  const double p0 = 0.25 * 1.0 / 2.0 + 0.75 * 1.0 / 10.0;  // a demo: both parts
  const double p1 = 0.75 * 0.5 / 10.0, p2 = 0.75 * 2.0 / 10.0;
  EXPECT_NEAR(b.probabilities[0], p0, 1e-6);
  EXPECT_NEAR(b.probabilities[1], p1, 1e-7);
  EXPECT_NEAR(b.probabilities[2], p2, 1e-7);
  // The least probable row (1) has the largest weight, 1.
  EXPECT_FLOAT_EQ(b.importance_weights[1], 1.0f);
  EXPECT_NEAR(b.importance_weights[0], std::pow(p0 / p1, -0.5), 1e-6);
  EXPECT_NEAR(b.importance_weights[2], std::pow(p2 / p1, -0.5), 1e-6);
  EXPECT_DOUBLE_EQ(b.beta, 0.5);
}

TEST(UnionImportanceWeights, NoDemoShareIsPlainPriority) {
  SampleBatch b = Rows({1.0f, 4.0f}, {1, 0});
  UnionImportanceWeights(UnionMix{5.0, 1.0, 0.0}, 1.0, &b);
  EXPECT_NEAR(b.probabilities[0], 0.2, 1e-7);
  EXPECT_NEAR(b.probabilities[1], 0.8, 1e-7);
  EXPECT_FLOAT_EQ(b.importance_weights[0], 1.0f);
  EXPECT_NEAR(b.importance_weights[1], 0.25, 1e-6);
}

TEST(UnionImportanceWeights, RejectsInconsistentInput) {
  SampleBatch b = Rows({1.0f}, {0});
  EXPECT_THROW(UnionImportanceWeights(UnionMix{0.0, 0.0, 0.0}, 1.0, &b), Error);
  EXPECT_THROW(UnionImportanceWeights(UnionMix{1.0, 0.0, 0.5}, 1.0, &b), Error);
  b.is_demo.clear();
  EXPECT_THROW(UnionImportanceWeights(UnionMix{1.0, 0.0, 0.0}, 1.0, &b), Error);
}

TEST(AppendRow, CopiesOneRowOfEveryArray) {
  SampleBatch from;
  from.Resize(2, 3, 2, 1, true);
  for (size_t i = 0; i < from.observations.size(); ++i)
    from.observations[i] = static_cast<float>(i);
  for (size_t i = 0; i < from.actions.size(); ++i) from.actions[i] = 100.0f + i;
  for (size_t i = 0; i < from.rewards.size(); ++i) from.rewards[i] = 200.0f + i;
  from.keys = {5, 9};
  from.lengths = {2, 1};
  from.is_demo = {0, 1};
  from.step_flags = {1, 2, 3, 4};
  SampleBatch to;
  AppendRow(from, 1, &to);
  ASSERT_EQ(to.batch_size, 1u);
  EXPECT_EQ(to.keys, std::vector<uint64_t>{9});
  EXPECT_EQ(to.lengths, std::vector<uint32_t>{1});
  EXPECT_EQ(to.is_demo, std::vector<uint8_t>{1});
  EXPECT_EQ(to.observations, (std::vector<float>{6, 7, 8, 9, 10, 11}));
  EXPECT_EQ(to.actions, (std::vector<float>{102, 103}));
  EXPECT_EQ(to.rewards, (std::vector<float>{202, 203}));
  EXPECT_EQ(to.step_flags, (std::vector<uint8_t>{3, 4}));
  EXPECT_EQ(to.behaviour_log_probs.size(), 2u);
  AppendRow(from, 0, &to);
  EXPECT_EQ(to.batch_size, 2u);
  EXPECT_EQ(to.keys, (std::vector<uint64_t>{9, 5}));
  EXPECT_THROW(AppendRow(from, 2, &to), Error);
  SampleBatch other;
  other.Resize(1, 4, 2, 1, false);
  EXPECT_THROW(AppendRow(other, 0, &to), Error);
}

}  // namespace
}  // namespace apprentice::replay
