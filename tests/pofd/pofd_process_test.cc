// The POfD cluster over loopback DDS: apprentice-discriminator + apprentice-learner +
// apprentice-actor on sparse CartPole with one demonstration made here. The learner must take
// the discriminator's weights (shaping on), and when the discriminator process is killed it must
// go on training with the last weights, flagging the warning on LearnerStats.extra.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <thread>

#include "core/dds/node.h"
#include "core/dds/reader.h"
#include "core/dds/sequence.h"
#include "core/demos/writer.h"
#include "tests/common/subprocess.h"
#include "tests/pofd/demo_util.h"

namespace apprentice::learner::pofd {
namespace {

using namespace std::chrono_literals;
using apprentice::testing::ChildProcess;

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

struct Snapshot {
  uint64_t updates = 0, policy_version = 0, discriminator_version = 0;
  std::map<std::string, double> extra;
  double Extra(const std::string& k) const {
    auto it = extra.find(k);
    return it == extra.end() ? -1 : it->second;
  }
};

class PofdCluster : public ::testing::Test {
 protected:
  void SetUp() override {
    run_ = apprentice::testing::UniqueRunId("pofd-cluster");
    dir_ = std::filesystem::temp_directory_path() / run_;
    std::filesystem::create_directories(dir_);
    const std::string demos = (dir_ / "demo.h5").string();
    demos::WriteDataset(demos, pofd_testing::ScriptedCartPole("cartpole", 1, 0.05, 3));
    config_ = (dir_ / "config.yaml").string();
    std::ofstream(config_)
        << "run: {name: " << run_ << ", dir: " << dir_.string() << ", seed: 1}\n"
        << "task: {name: cartpole-sparse2}\nalgorithm: pofd-ppo\ndemos: {path: " << demos << "}\n"
        << "actor: {envs: 4, chunk_length: 64}\n"
        << "learner: {batch_steps: 512, max_policy_lag: 1, stats_period_s: 0.2,\n"
        << "  wait_for_discriminator_s: 30, discriminator_stale_s: 2, ppo: {epochs: 2}}\n"
        << "discriminator: {round_steps: 256, min_policy_steps: 256, stats_period_s: 0.2}\n";
    node_ = std::make_unique<dds::Node>(dds::NodeOptions{0, run_, "observer"});
    stats_ = std::make_unique<dds::Reader<dds::LearnerStats>>(*node_);
  }
  void TearDown() override {
    children_.clear();
    stats_.reset();
    node_.reset();
    if (!HasFailure()) std::filesystem::remove_all(dir_);
  }

  ChildProcess& Start(const std::string& name, const std::string& bin,
                      const std::string& extra = "") {
    const std::string cmd = "exec '" + bin + "' --config '" + config_ + "' --id " + name + " " +
                            extra + " >'" + Log(name) + "' 2>&1";
    children_[name] =
        std::make_unique<ChildProcess>("/bin/sh", std::vector<std::string>{"-c", cmd});
    return *children_[name];
  }
  std::string Log(const std::string& name) const { return (dir_ / (name + ".log")).string(); }
  std::string Logs() const {
    std::string out;
    for (const auto& [name, c] : children_) {
      const std::string t = ReadText(Log(name));
      out += "----- " + name + " -----\n" + (t.size() > 3000 ? t.substr(t.size() - 3000) : t);
    }
    return out;
  }

  // Waits for learner stats satisfying pred; returns the last seen.
  template <typename Pred>
  Snapshot WaitFor(Pred pred, std::chrono::seconds timeout) {
    Snapshot last;
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
      stats_->Wait(200ms);
      bool done = false;
      stats_->Take([&](const dds::LearnerStats& s) {
        last.updates = s.updates;
        last.policy_version = s.policy_version;
        last.discriminator_version = s.discriminator_version;
        for (const auto& e : dds::View(s.extra))
          last.extra[std::string(dds::GetString(e.name))] = e.value;
        done = done || pred(last);
      });
      if (done) return last;
    }
    return last;
  }

  std::string run_, config_;
  std::filesystem::path dir_;
  std::unique_ptr<dds::Node> node_;
  std::unique_ptr<dds::Reader<dds::LearnerStats>> stats_;
  std::map<std::string, std::unique_ptr<ChildProcess>> children_;
};

TEST_F(PofdCluster, LearnerUsesDiscriminatorWeightsAndGoesOnWhenItDies) {
  ChildProcess& disc = Start("discriminator", APPRENTICE_DISCRIMINATOR_BIN);
  ChildProcess& learner = Start("learner", APPRENTICE_LEARNER_BIN);
  Start("actor-0", APPRENTICE_ACTOR_BIN);

  const Snapshot shaped = WaitFor(
      [](const Snapshot& s) {
        // Not stale too: a loaded machine can leave 2 s (discriminator_stale_s) between versions.
        return s.Extra("shaping_active") == 1 && s.discriminator_version >= 2 && s.updates >= 3 &&
               s.Extra("discriminator_stale") == 0;
      },
      90s);
  ASSERT_EQ(shaped.Extra("shaping_active"), 1) << Logs();
  EXPECT_GE(shaped.discriminator_version, 2u);
  EXPECT_EQ(shaped.Extra("discriminator_stale"), 0);
  EXPECT_GT(shaped.Extra("mean_bonus"), 0);  // −log D_w > 0 on every pair
  EXPECT_GE(shaped.Extra("discriminator_loads"), 1);

  disc.Signal(SIGKILL);  // no checkpoint, no goodbye: the writer just disappears
  ASSERT_TRUE(disc.Wait(5s).has_value());
  // DDS notices a killed process when its lease expires (about 10 s in Cyclone's default).
  const Snapshot warned =
      WaitFor([](const Snapshot& s) { return s.Extra("discriminator_alive") == 0; }, 40s);
  ASSERT_EQ(warned.Extra("discriminator_alive"), 0) << Logs();
  EXPECT_EQ(warned.Extra("discriminator_stale"), 1);
  const uint64_t at_warning = warned.updates;
  const uint64_t d_version = warned.discriminator_version;
  const Snapshot later =
      WaitFor([&](const Snapshot& s) { return s.updates >= at_warning + 3; }, 60s);
  EXPECT_GE(later.updates, at_warning + 3) << Logs();
  EXPECT_EQ(later.Extra("shaping_active"), 1);  // still shaping, with the last weights
  EXPECT_EQ(later.discriminator_version, d_version);
  EXPECT_GT(later.policy_version, warned.policy_version);
  EXPECT_FALSE(learner.Wait(0ms).has_value()) << Logs();
  EXPECT_NE(ReadText(Log("learner")).find("training goes on"), std::string::npos);

  children_.at("actor-0")->Signal(SIGTERM);
  learner.Signal(SIGTERM);
  EXPECT_EQ(learner.Wait(20s), std::optional<int>(0)) << Logs();
  EXPECT_TRUE(std::filesystem::exists(dir_ / "checkpoints" / "learner.ckpt"));
}

}  // namespace
}  // namespace apprentice::learner::pofd
