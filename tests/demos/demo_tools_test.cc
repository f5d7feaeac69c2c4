// The recorder, info and merge of apprentice-demos (tools/demos): both rewards recorded,
// truncation and noise options, seeded reproducibility, recording from a policy snapshot
// reproduces an evaluation of that snapshot, merge keeps episodes apart and names the file whose
// dimensions disagree.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "core/common/config.h"
#include "core/common/error.h"
#include "core/demos/reader.h"
#include "core/demos/writer.h"
#include "core/envs/registry.h"
#include "core/policy/policy_file.h"
#include "tools/demos/classic.h"
#include "tools/demos/dataset_tools.h"
#include "tools/demos/demonstrator.h"
#include "tools/demos/sources.h"

namespace apprentice::demo_tools {
namespace {

namespace fs = std::filesystem;

class DemoToolsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("apprentice_demo_tools_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

// Acts with a constant action: the simplest demonstrator.
class Constant final : public Demonstrator {
 public:
  explicit Constant(float a) : a_(a) {}
  void Act(envs::Env&, std::span<const float>, std::span<float> action) override {
    std::fill(action.begin(), action.end(), a_);
  }

 private:
  float a_;
};

TEST_F(DemoToolsTest, RecordsBothRewardsAndEpisodeStructure) {
  auto env = envs::MakeEnv("mountaincar-sparse1");
  MountainCarController pump;
  RecordOptions options;
  options.episodes = 3;
  std::vector<EpisodeSummary> summaries;
  const demos::DemoDataset data = Record(*env, pump, options, "test", &summaries);
  ASSERT_EQ(summaries.size(), 3u);
  EXPECT_EQ(data.task, "mountaincar-sparse1");
  EXPECT_EQ(data.obs_dim, 2);
  EXPECT_EQ(data.act_dim, 1);
  ASSERT_EQ(data.dense_rewards.size(), data.size());
  const auto episodes = data.Episodes();
  ASSERT_EQ(episodes.size(), 3u);
  for (size_t e = 0; e < 3; ++e) {
    // The energy pump reaches the goal: sparse +1 once, at the terminating step; dense −1 a step.
    EXPECT_TRUE(episodes[e].terminated);
    EXPECT_EQ(summaries[e].sparse_return, 1.0);
    EXPECT_EQ(summaries[e].dense_return, -static_cast<double>(episodes[e].length()));
    EXPECT_EQ(data.rewards[episodes[e].end - 1], 1.0f);
    EXPECT_EQ(data.episode_returns[e], summaries[e].dense_return);
    // next_observations[t] is observations[t + 1] inside an episode.
    for (size_t row = episodes[e].begin; row + 1 < episodes[e].end; ++row) {
      EXPECT_EQ(data.next_observation(row)[0], data.observation(row + 1)[0]);
    }
  }
  // Discrete task: stored actions are bin centres.
  for (float a : data.actions) EXPECT_TRUE(a == -1.0f + 1.0f / 3 || a == 1.0f - 1.0f / 3 || std::abs(a) < 1e-6) << a;
}

TEST_F(DemoToolsTest, TruncationCutsEpisodesAsTimeouts) {
  auto env = envs::MakeEnv("cartpole-sparse2");
  CartPoleController lqr;
  RecordOptions options;
  options.episodes = 2;
  options.truncate_steps = 40;
  const demos::DemoDataset data = Record(*env, lqr, options, "test");
  ASSERT_EQ(data.size(), 80u);
  const auto episodes = data.Episodes();
  ASSERT_EQ(episodes.size(), 2u);
  for (const auto& e : episodes) {
    EXPECT_EQ(e.length(), 40u);
    EXPECT_TRUE(e.truncated);
    EXPECT_FALSE(e.terminated);
  }
}

TEST_F(DemoToolsTest, NoiseDegradesAndSeedsReproduce) {
  auto env = envs::MakeEnv("cartpole");
  CartPoleController lqr;
  RecordOptions clean;
  clean.episodes = 3;
  RecordOptions noisy = clean;
  noisy.action_noise = 0.9;
  std::vector<EpisodeSummary> a, b, c;
  Record(*env, lqr, clean, "test", &a);
  const auto d1 = Record(*env, lqr, noisy, "test", &b);
  const auto d2 = Record(*env, lqr, noisy, "test", &c);
  double clean_sum = 0, noisy_sum = 0;
  for (int i = 0; i < 3; ++i) {
    clean_sum += a[i].dense_return;
    noisy_sum += b[i].dense_return;
  }
  EXPECT_EQ(clean_sum, 1500.0);  // the controller keeps the pole up for the whole 500 steps
  EXPECT_LT(noisy_sum, 0.8 * clean_sum);
  EXPECT_EQ(d1.actions, d2.actions);  // same seed, same noise
  noisy.seed = 2;
  const auto d3 = Record(*env, lqr, noisy, "test");
  EXPECT_NE(d1.actions, d3.actions);
}

TEST_F(DemoToolsTest, RecordingFromASnapshotReproducesItsEvaluation) {
  // A policy (random weights, deterministic net) saved as a snapshot file, as apprentice-ctl
  // snapshot writes it; recorded with zero noise, the dataset's returns must equal an
  // independent evaluation: mean action, episode j reset with seed + j.
  const Config config = Config::FromString("algorithm: ddpg\npolicy: {hidden: [32, 32]}\n", "test");
  auto env = envs::MakeEnv("reacher");
  const policy::PolicyConfig pc = policy::ReadPolicyConfig(config, env->spec());
  policy::ActingPolicy acting(pc, 7);
  policy::SavePolicySnapshot(Path("p.snap"), policy::SnapshotOf(acting, 12, "ddpg"));

  const policy::PolicySnapshot snap = policy::LoadPolicySnapshot(Path("p.snap"));
  PolicyDemonstrator demo(snap, config, env->spec());
  RecordOptions options;
  options.episodes = 4;
  options.seed = 100;
  const demos::DemoDataset data = Record(*env, demo, options, "test");
  demos::WriteDataset(Path("d.h5"), data);
  const demos::DemoDataset read = demos::ReadDataset(Path("d.h5"));

  std::mt19937_64 rng(0);
  std::vector<float> obs(env->spec().obs_dim), act(env->spec().act_dim);
  ASSERT_EQ(read.episode_returns.size(), 4u);
  for (int j = 0; j < 4; ++j) {
    env->Reset(100 + j, obs);
    double ret = 0;
    for (;;) {
      acting.Act(obs, 1, true, rng, act, {});
      for (int i = 0; i < env->spec().act_dim; ++i)
        act[i] = std::clamp(act[i], env->spec().act_low[i], env->spec().act_high[i]);
      const auto r = env->Step(act, obs);
      ret += r.dense_reward;
      if (r.terminated || r.truncated) break;
    }
    EXPECT_DOUBLE_EQ(read.episode_returns[j], ret) << "episode " << j;
    EXPECT_LT(ret, 0.0);  // reacher's dense reward is a negative distance
  }
  // A snapshot of another network shape is refused, naming the layout problem.
  const Config other = Config::FromString("algorithm: ddpg\npolicy: {hidden: [16]}\n", "test");
  EXPECT_THROW(PolicyDemonstrator(snap, other, env->spec()), Error);
}

TEST_F(DemoToolsTest, MergeConcatenatesAndKeepsEpisodesApart) {
  auto env = envs::MakeEnv("cartpole-sparse2");
  CartPoleController lqr;
  RecordOptions options;
  options.episodes = 2;
  options.truncate_steps = 30;
  auto a = Record(*env, lqr, options, "a");
  options.episodes = 1;
  options.seed = 9;
  auto b = Record(*env, lqr, options, "b");
  b.timeouts.back() = 0;  // a file that ends inside an episode
  demos::WriteDataset(Path("a.h5"), a);
  demos::WriteDataset(Path("b.h5"), b);
  const auto merged = MergeFiles({Path("a.h5"), Path("b.h5"), Path("a.h5")});
  EXPECT_EQ(merged.size(), 2 * a.size() + b.size());
  EXPECT_EQ(merged.Episodes().size(), 5u);  // b's open episode does not run into the next a
  ASSERT_EQ(merged.episode_returns.size(), 5u);
  EXPECT_EQ(merged.episode_returns[2], 30.0);
  EXPECT_EQ(merged.source, "merge(a + b + a)");
  demos::WriteDataset(Path("m.h5"), merged);
  const std::string info = FormatInfo(Path("m.h5"), demos::ReadDataset(Path("m.h5")));
  EXPECT_NE(info.find("episodes: 5"), std::string::npos) << info;
  EXPECT_NE(info.find("cartpole-sparse2"), std::string::npos) << info;
  EXPECT_NE(info.find("obs_dim:  4"), std::string::npos) << info;
}

TEST_F(DemoToolsTest, MergeErrorsNameTheFile) {
  auto cart = envs::MakeEnv("cartpole");
  auto car = envs::MakeEnv("mountaincar");
  Constant zero(0.0f);
  RecordOptions options;
  options.truncate_steps = 5;
  demos::WriteDataset(Path("cart.h5"), Record(*cart, zero, options, "x"));
  demos::WriteDataset(Path("car.h5"), Record(*car, zero, options, "x"));
  try {
    MergeFiles({Path("cart.h5"), Path("car.h5")});
    FAIL() << "dimension mismatch accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kDataFile);
    const std::string what = e.what();
    EXPECT_EQ(what.rfind(Path("car.h5") + ":", 0), 0u) << what;  // starts with the bad file
    EXPECT_NE(what.find("obs_dim 2"), std::string::npos) << what;
  }
  // Same dims, different tasks: refused unless asked for.
  auto cont = envs::MakeEnv("cartpole-continuous");
  demos::WriteDataset(Path("cont.h5"), Record(*cont, zero, options, "x"));
  EXPECT_THROW(MergeFiles({Path("cart.h5"), Path("cont.h5")}), Error);
  MergeOptions mixed;
  mixed.allow_mixed_tasks = true;
  EXPECT_EQ(MergeFiles({Path("cart.h5"), Path("cont.h5")}, mixed).size(), 10u);
  // A missing file: the reader's error names it.
  try {
    MergeFiles({Path("cart.h5"), Path("nope.h5")});
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("nope.h5"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace apprentice::demo_tools
