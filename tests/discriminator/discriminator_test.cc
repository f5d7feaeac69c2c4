#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "core/common/error.h"
#include "core/discriminator/trainer.h"
#include "core/shaping/reward_shaping.h"
#include "discriminator_server/server.h"
#include "tests/common/subprocess.h"
#include "tests/discriminator/synthetic.h"

namespace apprentice::discriminator {
namespace {

DiscriminatorSettings Settings() {
  DiscriminatorSettings s;
  s.spec.obs_dim = 3;
  s.spec.act_dim = 1;
  s.spec.hidden = {32, 32};
  s.batch_size = 128;
  s.window_steps = 4000;
  s.learning_rate = 1e-3f;
  s.seed = 3;
  return s;
}

TEST(DiscriminatorTrainer, SeparatesTwoKnownDistributions) {
  const envs::EnvSpec spec = testing::Spec();
  // Expert pairs around +0.6, policy pairs around −0.6 (σ 0.5): the Bayes accuracy is ~0.99.
  DiscriminatorTrainer t(Settings(), spec, testing::Dataset(2000, 0.6f, 0.5f, 1));
  std::vector<float> obs, act;
  testing::Cloud(3000, 3, 1, -0.6f, 0.5f, 2, obs, act);
  const std::vector<float> rewards(3000, 0.0f);
  t.AddPolicySteps(obs, act, rewards, 3000);
  const TrainReport first = t.Train(1);
  TrainReport last;
  for (int i = 0; i < 30; ++i) last = t.Train(10);
  EXPECT_EQ(t.updates(), 301u);
  EXPECT_LT(last.loss, first.loss * 0.5);
  EXPECT_GT(last.expert_accuracy, 0.95);
  EXPECT_GT(last.policy_accuracy, 0.95);

  // Held-out pairs of both clouds: expert ones get logit > 0, and the larger POfD bonus.
  std::vector<float> eo, ea, po, pa;
  testing::Cloud(500, 3, 1, 0.6f, 0.5f, 10, eo, ea);
  testing::Cloud(500, 3, 1, -0.6f, 0.5f, 11, po, pa);
  auto& m = t.model();
  const nets::RowVector le =
      m.Logits(nets::ConstMatrixMap(eo.data(), 3, 500), nets::ConstMatrixMap(ea.data(), 1, 500));
  const nets::RowVector lp =
      m.Logits(nets::ConstMatrixMap(po.data(), 3, 500), nets::ConstMatrixMap(pa.data(), 1, 500));
  EXPECT_GT((le.array() > 0).cast<double>().mean(), 0.95);
  EXPECT_GT((lp.array() < 0).cast<double>().mean(), 0.95);
  double be = 0, bp = 0;
  for (int i = 0; i < 500; ++i) {
    be += shaping::NegLogDw(le(i));
    bp += shaping::NegLogDw(lp(i));
  }
  EXPECT_GT(be / 500, 5 * (bp / 500));  // the shaped reward pays for expert-like pairs

  const auto rr = t.Rewards({1.0f, 0.1f}, 1000);
  EXPECT_GT(rr.mean_expert_bonus, rr.mean_bonus);
  EXPECT_NEAR(rr.mean_shaped_reward, 0.1 * rr.mean_bonus, 1e-6);
}

TEST(DiscriminatorTrainer, CannotSeparateIdenticalDistributions) {
  DiscriminatorTrainer t(Settings(), testing::Spec(), testing::Dataset(3000, 0.0f, 1.0f, 1));
  std::vector<float> obs, act;
  testing::Cloud(3000, 3, 1, 0.0f, 1.0f, 2, obs, act);
  t.AddPolicySteps(obs, act, std::vector<float>(3000, 0.0f), 3000);
  TrainReport r;
  for (int i = 0; i < 10; ++i) r = t.Train(10);
  // Near chance: the loss stays near 2·log 2 and accuracies near one half.
  EXPECT_GT(r.loss, 2 * std::log(2.0) * 0.85);
  EXPECT_LT(std::abs(r.expert_accuracy + r.policy_accuracy - 1.0), 0.3);
}

TEST(DiscriminatorTrainer, WindowKeepsTheNewestSteps) {
  DiscriminatorSettings s = Settings();
  s.window_steps = 100;
  DiscriminatorTrainer t(s, testing::Spec(), testing::Dataset(100, 0.0f, 1.0f, 1));
  std::vector<float> obs, act;
  testing::Cloud(250, 3, 1, 0.0f, 1.0f, 2, obs, act);
  t.AddPolicySteps(obs, act, std::vector<float>(250, 1.0f), 250);
  EXPECT_EQ(t.window_size(), 100u);
  EXPECT_EQ(t.policy_steps_added(), 250u);
  EXPECT_NEAR(t.Rewards({1.0f, 0.0f}, 100).mean_shaped_reward, 1.0, 1e-6);
}

TEST(DiscriminatorTrainer, CheckpointRoundTripsAndCorruptionIsRefused) {
  const auto dir =
      std::filesystem::temp_directory_path() / apprentice::testing::UniqueRunId("disc-ckpt");
  const std::string path = (dir / "d.ckpt").string();
  DiscriminatorTrainer a(Settings(), testing::Spec(), testing::Dataset(500, 0.5f, 0.5f, 1));
  std::vector<float> obs, act;
  testing::Cloud(500, 3, 1, -0.5f, 0.5f, 2, obs, act);
  a.AddPolicySteps(obs, act, std::vector<float>(500, 0.0f), 500);
  a.Train(20);
  SaveDiscriminatorCheckpoint(a, 7, path);
  DiscriminatorSettings other = Settings();
  other.seed = 99;
  DiscriminatorTrainer b(other, testing::Spec(), testing::Dataset(500, 0.5f, 0.5f, 1));
  EXPECT_EQ(LoadDiscriminatorCheckpoint(b, path), 7u);
  EXPECT_EQ(b.updates(), 20u);
  const nets::ConstMatrixMap o(obs.data(), 3, 10), ac(act.data(), 1, 10);
  const nets::RowVector la = a.model().Logits(o, ac);
  const nets::RowVector lb = b.model().Logits(o, ac);
  EXPECT_LT((la - lb).cwiseAbs().maxCoeff(), 1e-6f);

  {  // flip one byte in the middle
    std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(std::filesystem::file_size(path) / 2));
    f.put('\x5a');
  }
  try {
    LoadDiscriminatorCheckpoint(b, path);
    ADD_FAILURE() << "loaded a corrupted checkpoint";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kCorrupt);
  }
  DiscriminatorSettings wide = Settings();
  wide.spec.hidden = {8};
  DiscriminatorTrainer c(wide, testing::Spec(), testing::Dataset(10, 0.0f, 1.0f, 1));
  SaveDiscriminatorCheckpoint(a, 7, path);
  EXPECT_THROW(LoadDiscriminatorCheckpoint(c, path), Error);
  std::filesystem::remove_all(dir);
}

TEST(DiscriminatorSettings, ReadsKeysAndRejectsBadOnes) {
  const Config c = Config::FromString(
      "run: {name: r1}\ntask: {name: cartpole}\nalgorithm: pofd-ppo\ndemos: {path: d.h5}\n"
      "discriminator: {hidden: [64], batch_size: 32, entropy_weight: 0.01}",
      "t.yaml");
  const DiscriminatorSettings s = ReadDiscriminatorSettings(c);
  EXPECT_EQ(s.spec.hidden, std::vector<int>{64});
  EXPECT_EQ(s.spec.obs_dim, 4);
  EXPECT_EQ(s.batch_size, 32);
  EXPECT_FLOAT_EQ(s.entropy_weight, 0.01f);
  EXPECT_FLOAT_EQ(s.shaping.At(0).lambda1, 0.1f);
  EXPECT_EQ(s.checkpoint_path, "runs/r1/checkpoints/discriminator.ckpt");
  for (const char* bad : {"discriminator: {batch_size: 0}", "discriminator: {learning_rate: -1}",
                          "discriminator: {min_policy_steps: 100000}", "demos: {path: ''}"}) {
    Config merged = Config::FromString(
        std::string("task: {name: cartpole}\n") +
            (std::string(bad).rfind("demos", 0) == 0 ? "" : "demos: {path: d.h5}\n") + bad,
        "b.yaml");
    try {
      ReadDiscriminatorSettings(merged);
      ADD_FAILURE() << "accepted " << bad;
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::kConfig) << e.what();
    }
  }
}

}  // namespace
}  // namespace apprentice::discriminator
