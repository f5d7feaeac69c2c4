// apprentice-learner as a process: exit codes, checkpoint on SIGTERM, --resume continuing the
// policy version and the counters, a corrupt checkpoint refused, and the critic warm-up. The replay
// server runs with a demonstration file so the learner can (pre)train without actors.
#include <gtest/gtest.h>

#include <fstream>
#include <random>
#include <thread>

#include "core/dds/node.h"
#include "core/dds/reader.h"
#include "core/dds/sequence.h"
#include "core/demos/writer.h"
#include "learner/checkpoint_file.h"
#include "tests/learner/cluster.h"
#include "tests/learner/random_demos.h"

namespace apprentice::learner {
namespace {

using namespace std::chrono_literals;
using testing::Cluster;

std::string Config(const std::string& demos) {
  return "task: {name: inverted-pendulum}\nalgorithm: ddpgfd\npolicy: {hidden: [32, 32]}\n"
         "replay:\n  obs_dim: 4\n  act_dim: 1\n  demos: " +
         demos +
         "\n"
         "  max_request_wait_ms: 300\n"
         "  tables: {prioritized: {capacity: 10000, min_size_to_sample: 100, max_sequence_length: "
         "11}}\n"
         "learner:\n  batch_size: 32\n  n_step: 5\n  critic: {hidden: [32, 32]}\n"
         "  pretrain: {steps: 100000000, actor: true}\n  publish_every: 20\n  checkpoint: "
         "{every_s: 0}\n";
}

struct Seen {
  uint64_t max_version = 0, min_version = UINT64_MAX;
  uint64_t updates_at_min_version = 0;
};

// from: only weights of this sender id (empty: any), so a late sample of the first learner is
// never taken for the resumed one's.
void Collect(dds::Reader<dds::PolicyWeights>& r, Seen& s, const std::string& from = "") {
  r.Take([&](const dds::PolicyWeights& w) {
    if (!from.empty() && dds::GetString(w.header.sender_id) != from) return;
    s.max_version = std::max(s.max_version, w.version);
    if (w.version < s.min_version) {
      s.min_version = w.version;
      s.updates_at_min_version = w.learner_updates;
    }
  });
}

// learner.pretrain.critic_warmup: after pretraining, the first N training updates step the
// critic only, so neither the policy nor its published version moves until they are done. An
// actor supplies the agent steps that training batches need.
TEST(LearnerProcess, CriticWarmupHoldsThePolicyAfterPretraining) {
  Cluster c("learner-warmup", "");
  c.Keep();
  const std::string demos = testing::WriteRandomDemos(c.dir(), 2);
  std::string config = Config(demos);
  const std::string pretrain = "pretrain: {steps: 100000000, actor: true}";
  config.replace(config.find(pretrain), pretrain.size(),
                 "pretrain: {steps: 40, actor: true, critic_warmup: 100000000}");
  std::ofstream(c.config(), std::ios::app) << config;
  dds::Node node({0, c.run(), "test-observer"});
  dds::Reader<dds::LearnerStats> stats(node);
  c.Start("replay", APPRENTICE_REPLAY_BIN, {});
  c.Start("actor-0", APPRENTICE_ACTOR_BIN, {});  // training batches need agent steps
  c.Start("learner", APPRENTICE_LEARNER_BIN, {});
  double train_updates = 0;
  const auto deadline = std::chrono::steady_clock::now() + 60s;
  while (train_updates < 200 && std::chrono::steady_clock::now() < deadline) {
    stats.Wait(200ms);
    stats.Take([&](const dds::LearnerStats& s) {
      for (const auto& e : dds::View(s.extra))
        if (dds::GetString(e.name) == "train_updates")
          train_updates = std::max(train_updates, e.value);
    });
  }
  ASSERT_GE(train_updates, 200) << c.Logs();
  ASSERT_EQ(c.Stop("learner"), 0) << c.Logs();
  const CheckpointReader r =
      CheckpointReader::ReadFrom((c.dir() / "checkpoints" / "learner.ckpt").string());
  EXPECT_EQ(r.GetU64("learner.pretrain_updates"), 40u);
  EXPECT_GE(r.GetU64("learner.train_updates"), 200u);
  EXPECT_EQ(r.GetU64("agent.actor_updates"), 40u);  // the pretraining's, none since
  // Published during pretraining (every 20 updates), when it ends and at exit; training without
  // the warm-up would have published 10 more versions by now (every 20 updates).
  EXPECT_LE(r.GetU64("learner.policy_version"), 4u);
  EXPECT_NE(testing::ReadText(c.Log("learner")).find("critic only for the first"),
            std::string::npos);
  c.StopAll();
  std::filesystem::remove_all(c.dir());
}

TEST(LearnerProcess, HelpAndConfigErrorsGiveTheirExitCodes) {
  apprentice::testing::ChildProcess help(APPRENTICE_LEARNER_BIN, {"--help"});
  EXPECT_EQ(help.Wait(10s), 0);
  Cluster c("learner-bad", "task: {name: inverted-pendulum}\nalgorithm: sarsa\n");
  c.Start("learner", APPRENTICE_LEARNER_BIN, {});
  EXPECT_EQ(c.child("learner").Wait(20s), 2) << c.Logs();
  apprentice::testing::ChildProcess no_config(APPRENTICE_LEARNER_BIN, {"--run", "x"});
  EXPECT_EQ(no_config.Wait(10s), 2);
}

TEST(LearnerProcess, ResumeContinuesPolicyVersionAndCounters) {
  // The resumed learner has an id of its own ("learner-resumed"), so the replay server serves
  // any learner (dds.learner_id ""): a restart it tells by the newer start of its writer.
  Cluster c("learner-resume", "dds: {learner_id: \"\"}\n");
  c.Keep();
  const std::string demos = testing::WriteRandomDemos(c.dir(), 1);
  std::ofstream(c.config(), std::ios::app) << Config(demos);
  dds::Node node({0, c.run(), "test-observer"});
  dds::Reader<dds::PolicyWeights> weights(node);
  c.Start("replay", APPRENTICE_REPLAY_BIN, {});
  c.Start("learner", APPRENTICE_LEARNER_BIN, {});
  Seen first;
  const auto deadline = std::chrono::steady_clock::now() + 60s;
  while (first.max_version < 5 && std::chrono::steady_clock::now() < deadline) {
    weights.Wait(200ms);
    Collect(weights, first);
  }
  ASSERT_GE(first.max_version, 5u) << c.Logs();
  ASSERT_EQ(c.Stop("learner"), 0) << c.Logs();
  const std::string ckpt = (c.dir() / "checkpoints" / "learner.ckpt").string();
  const CheckpointReader r1 = CheckpointReader::ReadFrom(ckpt);
  const uint64_t v1 = r1.GetU64("learner.policy_version");
  const uint64_t u1 = r1.GetU64("agent.updates");
  EXPECT_EQ(r1.GetU64("learner.pretrain_updates"), u1);  // still pretraining
  EXPECT_GE(v1, first.max_version);
  EXPECT_GE(u1, 5u * 20);

  // Resumed: the first publication is version v1 + 1, made before any new update.
  weights.Take([](const dds::PolicyWeights&) {});
  c.Start("learner-resumed", APPRENTICE_LEARNER_BIN,
          {"--resume", "--set", "learner.publish_every=100000000"});
  Seen second;
  const auto deadline2 = std::chrono::steady_clock::now() + 60s;
  while (second.max_version == 0 && std::chrono::steady_clock::now() < deadline2) {
    weights.Wait(200ms);
    Collect(weights, second, "learner-resumed");
  }
  ASSERT_EQ(second.min_version, v1 + 1) << c.Logs();
  EXPECT_EQ(second.updates_at_min_version, u1);
  // Some more pretraining: wait until the resumed learner reports updates beyond u1 (how long
  // that takes depends on the machine's load, so no fixed sleep).
  dds::Reader<dds::LearnerStats> stats(node);
  uint64_t resumed_updates = 0;
  const auto deadline3 = std::chrono::steady_clock::now() + 60s;
  while (resumed_updates <= u1 + 10 && std::chrono::steady_clock::now() < deadline3) {
    stats.Wait(200ms);
    stats.Take([&](const dds::LearnerStats& s) {
      resumed_updates = std::max<uint64_t>(resumed_updates, s.updates);
    });
  }
  ASSERT_GT(resumed_updates, u1) << c.Logs();
  ASSERT_EQ(c.Stop("learner-resumed"), 0) << c.Logs();
  const CheckpointReader r2 = CheckpointReader::ReadFrom(ckpt);
  EXPECT_EQ(r2.GetU64("learner.policy_version"),
            v1 + 2);  // the resume publication and the exit one
  EXPECT_GT(r2.GetU64("agent.updates"), u1);
  EXPECT_EQ(r2.GetU64("learner.pretrain_updates"), r2.GetU64("agent.updates"));

  // A corrupted checkpoint is refused (exit 2, naming the file), never loaded.
  std::vector<char> bytes;
  {
    std::ifstream in(ckpt, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  bytes[bytes.size() / 2] ^= 0x01;
  std::ofstream(ckpt, std::ios::binary | std::ios::trunc)
      .write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  c.Start("learner-corrupt", APPRENTICE_LEARNER_BIN, {"--resume"});
  EXPECT_EQ(c.child("learner-corrupt").Wait(30s), 2) << c.Logs();
  EXPECT_NE(testing::ReadText(c.Log("learner-corrupt")).find("checksum"), std::string::npos);
  c.StopAll();
  std::filesystem::remove_all(c.dir());
}

}  // namespace
}  // namespace apprentice::learner
