#include <gtest/gtest.h>

#include <filesystem>

#include "core/common/error.h"
#include "core/envs/registry.h"
#include "core/nets/serialisation.h"
#include "core/policy/acting_policy.h"
#include "core/policy/policy_file.h"
#include "tests/common/subprocess.h"

namespace apprentice::policy {
namespace {

Config MakeConfig(const std::string& yaml) { return Config::FromString(yaml, "p.yaml"); }

TEST(PolicyConfigTest, AlgorithmPicksTheKindAndDefaults) {
  auto spec = envs::MakeEnv("hopper")->spec();
  auto d = ReadPolicyConfig(MakeConfig("algorithm: ddpgfd\n"), spec);
  EXPECT_EQ(d.kind, PolicyKind::kDeterministic);
  EXPECT_EQ(d.deterministic.hidden, (std::vector<int>{256, 256}));
  EXPECT_EQ(d.deterministic.obs_dim, 11);
  auto g = ReadPolicyConfig(MakeConfig("algorithm: pofd-trpo\npolicy: {hidden: [32, 32]}\n"), spec);
  EXPECT_EQ(g.kind, PolicyKind::kGaussian);
  EXPECT_TRUE(g.normalise_observations);
  EXPECT_EQ(g.gaussian.hidden, (std::vector<int>{32, 32}));
  EXPECT_THROW(ReadPolicyConfig(MakeConfig("algorithm: sac\n"), spec), Error);
  try {
    ReadPolicyConfig(MakeConfig("policy: {activation: gelu}\n"), spec);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'policy.activation'"), std::string::npos) << e.what();
  }
}

// policy.normaliser_min_std reaches the acting policy: with statistics of a dimension that never
// varied, a departure moves the action only where the floor keeps the input off its clip.
TEST(ActingPolicyTest, NormaliserMinStdComesFromTheConfig) {
  auto spec = envs::MakeEnv("inverted-pendulum")->spec();
  const auto floored_cfg = ReadPolicyConfig(
      MakeConfig(
          "algorithm: ddpg\npolicy: {normalise_observations: true, normaliser_min_std: 0.5}\n"),
      spec);
  EXPECT_FLOAT_EQ(floored_cfg.normaliser_min_std, 0.5f);
  const auto plain_cfg = ReadPolicyConfig(
      MakeConfig("algorithm: ddpg\npolicy: {normalise_observations: true}\n"), spec);
  EXPECT_FLOAT_EQ(plain_cfg.normaliser_min_std, 0.0f);
  EXPECT_THROW(ReadPolicyConfig(MakeConfig("policy: {normaliser_min_std: -1}\n"), spec), Error);
  ActingPolicy floored(floored_cfg, 3), plain(plain_cfg, 3);
  for (auto& v : floored.parameters().values()) v *= 30.0f;  // outputs far from 0
  nets::NormaliserState stats;
  stats.mean = {0, 0, 0, 0};
  stats.var = {0, 0, 0, 0};  // nothing ever varied
  stats.count = 100;
  const nets::FlatWeights w = nets::ExportWeights(floored.parameters());
  floored.Load(w.layout, w.layout_hash, w.values, &stats);
  plain.Load(w.layout, w.layout_hash, w.values, &stats);
  std::mt19937_64 rng(1);
  std::vector<float> small{0.01f, 0, 0, 0}, large{0.02f, 0, 0, 0}, a(1), b(1), c(1), d(1);
  floored.Act(small, 1, true, rng, a, {});
  floored.Act(large, 1, true, rng, b, {});
  plain.Act(small, 1, true, rng, c, {});
  plain.Act(large, 1, true, rng, d, {});
  EXPECT_NE(a[0], b[0]);  // 0.02 and 0.04 after the floor
  EXPECT_EQ(c[0], d[0]);  // both clipped to 10 without it
}

TEST(ActingPolicyTest, GaussianMeanIsDeterministicAndSamplesHaveLogProbs) {
  auto spec = envs::MakeEnv("inverted-pendulum")->spec();
  ActingPolicy p(ReadPolicyConfig(MakeConfig("algorithm: ppo\n"), spec), 1);
  std::vector<float> obs{0.1f, -0.2f, 0.3f, 0.0f, 0.5f, 0.5f, 0.5f, 0.5f}, a1(2), a2(2), lp(2);
  std::mt19937_64 rng(1);
  p.Act(obs, 2, true, rng, a1, lp);
  p.Act(obs, 2, true, rng, a2, lp);
  EXPECT_EQ(a1, a2);
  p.Act(obs, 2, false, rng, a2, lp);
  EXPECT_NE(a1, a2);
  EXPECT_LT(lp[0], 1.0f);  // a log-density of a 1-D Gaussian with σ = e^-0.5 is at most ~-0.42
  std::vector<float> wrong(3);
  EXPECT_THROW(p.Act(obs, 2, true, rng, wrong, lp), Error);
}

TEST(PolicyFileTest, SnapshotRoundTripActsTheSame) {
  auto spec = envs::MakeEnv("hopper")->spec();
  auto cfg = ReadPolicyConfig(MakeConfig("algorithm: ddpg\npolicy: {hidden: [32, 32]}\n"), spec);
  ActingPolicy a(cfg, 5), b(cfg, 6);
  for (auto& v : a.parameters().values()) v *= 50.0f;  // outputs far from 0
  const auto dir =
      std::filesystem::temp_directory_path() / apprentice::testing::UniqueRunId("policy");
  const std::string path = (dir / "policy.snapshot").string();
  SavePolicySnapshot(path, SnapshotOf(a, 9, "ddpg"));
  auto s = LoadPolicySnapshot(path);
  EXPECT_EQ(s.version, 9u);
  EXPECT_EQ(s.algorithm, "ddpg");
  LoadInto(s, b);
  std::vector<float> obs(11, 0.3f), xa(3), xb(3), none;
  std::mt19937_64 rng(0);
  a.Act(obs, 1, true, rng, xa, none);
  b.Act(obs, 1, true, rng, xb, none);
  EXPECT_EQ(xa, xb);
  auto other = ReadPolicyConfig(MakeConfig("algorithm: ddpg\npolicy: {hidden: [16, 16]}\n"), spec);
  ActingPolicy c(other, 1);
  EXPECT_THROW(LoadInto(s, c), Error);
}

}  // namespace
}  // namespace apprentice::policy
