// apprentice-discriminator as a process over loopback DDS, fed by a fake actor in this test.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "core/dds/node.h"
#include "core/dds/reader.h"
#include "core/dds/sequence.h"
#include "core/dds/writer.h"
#include "core/demos/writer.h"
#include "tests/common/subprocess.h"
#include "tests/discriminator/synthetic.h"

namespace apprentice::discriminator {
namespace {

using namespace std::chrono_literals;
using apprentice::testing::ChildProcess;

const std::string kBin = APPRENTICE_DISCRIMINATOR_BIN;

std::string Shell(const std::string& args, const std::string& log) {
  return "exec '" + kBin + "' " + args + " >'" + log + "' 2>&1";
}

int RunToExit(const std::string& args, const std::string& log) {
  ChildProcess p("/bin/sh", {"-c", Shell(args, log)});
  const auto code = p.Wait(30s);
  return code ? *code : -1;
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

class DiscriminatorProcess : public ::testing::Test {
 protected:
  void SetUp() override {
    run_ = apprentice::testing::UniqueRunId("disc-proc");
    dir_ = std::filesystem::temp_directory_path() / run_;
    std::filesystem::create_directories(dir_);
    demos_ = (dir_ / "demos.h5").string();
    demos::WriteDataset(demos_, testing::Dataset(1000, 0.6f, 0.5f, 1, 4, 1));
    config_ = (dir_ / "config.yaml").string();
    std::ofstream(config_)
        << "run: {name: " << run_ << ", dir: " << dir_.string() << ", seed: 1}\n"
        << "task: {name: cartpole}\nalgorithm: pofd-ppo\ndemos: {path: " << demos_ << "}\n"
        << "discriminator: {hidden: [32, 32], batch_size: 128, round_steps: 256,\n"
        << "  min_policy_steps: 256, updates_per_round: 20, learning_rate: 0.001,\n"
        << "  stats_period_s: 0.2}\n";
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string Log(const std::string& name) const { return (dir_ / (name + ".log")).string(); }

  std::string run_, demos_, config_;
  std::filesystem::path dir_;
};

TEST_F(DiscriminatorProcess, HelpAndUsageErrors) {
  EXPECT_EQ(RunToExit("--help", Log("help")), 0);
  EXPECT_NE(ReadText(Log("help")).find("--config"), std::string::npos);
  EXPECT_EQ(RunToExit("--no-such-flag", Log("flag")), 2);
  const std::string bad = (dir_ / "bad.yaml").string();
  std::ofstream(bad)
      << "run: {name: x}\ntask: {name: cartpole}\nalgorithm: pofd-ppo\n";  // no demos
  EXPECT_EQ(RunToExit("--config '" + bad + "'", Log("nodemos")), 2);
  EXPECT_NE(ReadText(Log("nodemos")).find("demos"), std::string::npos);
  const std::string missing = (dir_ / "missing.yaml").string();
  std::ofstream(missing) << "run: {name: x}\ntask: {name: cartpole}\nalgorithm: pofd-ppo\n"
                            "demos: {path: /nonexistent/demos.h5}\n";
  EXPECT_NE(RunToExit("--config '" + missing + "'", Log("missing")), 0);
}

struct FakeActor {
  explicit FakeActor(const std::string& run) : node({0, run, "actor-0"}), writer(node) {}
  void Publish(int steps, float mean, bool evaluation, uint64_t version) {
    std::vector<float> obs, act, next(4, 0.0f);
    testing::Cloud(steps, 4, 1, mean, 0.5f, seed++, obs, act);
    std::vector<float> rew(steps, 1.0f), dense(steps, 1.0f), logp(steps, -1.0f);
    std::vector<uint8_t> flags(steps, 0);
    std::vector<uint32_t> bounds{static_cast<uint32_t>(steps - 1)};
    dds::TrajectoryChunk c{};
    c.policy_version = version;
    c.episode_id = seed;
    c.obs_dim = 4;
    c.act_dim = 1;
    c.num_steps = static_cast<uint32_t>(steps);
    c.evaluation = evaluation;
    dds::Borrow(c.observations, obs);
    dds::Borrow(c.actions, act);
    dds::Borrow(c.rewards, rew);
    dds::Borrow(c.dense_rewards, dense);
    dds::Borrow(c.behaviour_log_probs, logp);
    dds::Borrow(c.step_flags, flags);
    dds::Borrow(c.boundary_steps, bounds);
    dds::Borrow(c.boundary_next_observations, next);
    ASSERT_EQ(writer.Write(c), dds::WriteResult::kOk);
  }
  dds::Node node;
  dds::Writer<dds::TrajectoryChunk> writer;
  uint64_t seed = 100;
};

TEST_F(DiscriminatorProcess, TrainsOnChunksPublishesVersionsAndCheckpointsOnSigterm) {
  dds::Node observer({0, run_, "observer"});
  dds::Reader<dds::DiscriminatorWeights> weights(observer);
  dds::Reader<dds::DiscriminatorStats> stats(observer);
  FakeActor actor(run_);
  ChildProcess server(
      "/bin/sh", {"-c", Shell("--config '" + config_ + "' --id discriminator", Log("server"))});
  ASSERT_TRUE(actor.writer.WaitForReaders(1, 20s)) << ReadText(Log("server"));
  std::this_thread::sleep_for(300ms);

  actor.Publish(64, -0.6f, /*evaluation=*/true, 1);  // ignored
  actor.Publish(64, -0.6f, false, 0);                // random warm-up: ignored
  uint64_t newest = 0, updates = 0;
  double expert_acc = 0, policy_acc = 0, ignored = 0;
  const auto deadline = std::chrono::steady_clock::now() + 40s;
  while (std::chrono::steady_clock::now() < deadline &&
         (newest < 6 || expert_acc < 0.9 || policy_acc < 0.9)) {
    actor.Publish(128, -0.6f, false, 1);
    weights.Take([&](const dds::DiscriminatorWeights& w) {
      EXPECT_GT(w.version, newest);  // versions only grow
      newest = w.version;
      updates = w.updates;
      EXPECT_EQ(w.input_mean._length, 5u);
    });
    stats.Take([&](const dds::DiscriminatorStats& s) {
      expert_acc = s.expert_accuracy;
      policy_acc = s.policy_accuracy;
      for (const auto& e : dds::View(s.extra))
        if (dds::GetString(e.name) == "ignored_chunks") ignored = e.value;
    });
    std::this_thread::sleep_for(50ms);
  }
  EXPECT_GE(newest, 6u) << ReadText(Log("server"));
  EXPECT_EQ(updates, newest * 20);
  EXPECT_GT(expert_acc, 0.9);
  EXPECT_GT(policy_acc, 0.9);
  EXPECT_EQ(ignored, 2.0);

  server.Signal(SIGTERM);
  ASSERT_EQ(server.Wait(20s), std::optional<int>(0)) << ReadText(Log("server"));
  const auto ckpt = dir_ / "checkpoints" / "discriminator.ckpt";
  ASSERT_TRUE(std::filesystem::exists(ckpt)) << ReadText(Log("server"));

  // --resume: the restored weights are published at once, before any new chunk.
  dds::Node late({0, run_, "late"});
  dds::Reader<dds::DiscriminatorWeights> late_weights(late);
  ChildProcess resumed(
      "/bin/sh",
      {"-c", Shell("--config '" + config_ + "' --id discriminator --resume", Log("resumed"))});
  uint64_t restored = 0;
  const auto until = std::chrono::steady_clock::now() + 20s;
  while (restored == 0 && std::chrono::steady_clock::now() < until) {
    late_weights.Wait(200ms);
    late_weights.Take([&](const dds::DiscriminatorWeights& w) { restored = w.version; });
  }
  EXPECT_GE(restored, newest) << ReadText(Log("resumed"));
  resumed.Signal(SIGTERM);
  EXPECT_EQ(resumed.Wait(20s), std::optional<int>(0)) << ReadText(Log("resumed"));
}

}  // namespace
}  // namespace apprentice::discriminator
