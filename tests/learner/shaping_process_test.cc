// apprentice-learner (ddpgfd) with learner.shaping.lambda1 > 0 as a process: it follows the
// discriminator weights topic, trains on unshaped rewards until weights arrive (and says so),
// then shapes every sampled sequence (here demonstrations: the learner is pretraining) with the
// newest weights and reports the version it used. A fake discriminator in the test publishes
// weights whose logit is a known constant c everywhere, so the learner's mean −log D_w must be
// exactly softplus(c); a second version with another c must replace it; when the fake goes away
// the learner keeps shaping with the last weights and flags them stale.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <random>

#include "core/demos/writer.h"
#include "core/dds/node.h"
#include "core/dds/reader.h"
#include "core/dds/sequence.h"
#include "core/dds/writer.h"
#include "core/nets/serialisation.h"
#include "core/shaping/discriminator_model.h"
#include "tests/learner/cluster.h"
#include "tests/learner/random_demos.h"

namespace apprentice::learner {
namespace {

using namespace std::chrono_literals;
using testing::Cluster;

constexpr float kLambda1 = 0.5f;

std::string Yaml(const std::string& demos) {
  return "task: {name: inverted-pendulum}\nalgorithm: ddpgfd\npolicy: {hidden: [32, 32]}\n"
         "replay:\n  obs_dim: 4\n  act_dim: 1\n  demos: " + demos + "\n"
         "  max_request_wait_ms: 300\n"
         "  tables: {prioritized: {capacity: 10000, min_size_to_sample: 100, max_sequence_length: 6}}\n"
         "learner:\n  batch_size: 32\n  n_step: 5\n  critic: {hidden: [32, 32]}\n"
         "  pretrain: {steps: 100000000, actor: true}\n  publish_every: 50\n  checkpoint: {every_s: 0}\n"
         "  stats_period_s: 0.2\n  discriminator_stale_s: 60\n  shaping: {lambda1: 0.5}\n"
         "discriminator: {hidden: [8]}\n";
}

// A stand-in discriminator server whose network outputs the logit c for every (s, a).
struct FakeDiscriminator {
  FakeDiscriminator(const std::string& run, const Config& config)
      : node({0, run, "discriminator"}), model(shaping::ReadDiscriminatorSpec(config, Spec()), Spec(), 1), writer(node) {}
  static envs::EnvSpec Spec() {
    envs::EnvSpec s;
    s.obs_dim = 4;
    s.act_dim = 1;
    s.act_low = {-3.0f};
    s.act_high = {3.0f};
    return s;
  }
  void Publish(uint64_t version, float c) {
    nets::Parameters& p = model.net().parameters();
    p.values().setZero();
    const int last = static_cast<int>(p.layout().tensors().size()) - 1;
    EXPECT_EQ(p.layout().tensor(last).name, "d.l1.b");
    p.tensor(last)(0, 0) = c;
    const nets::FlatWeights flat = nets::ExportWeights(p);
    values = flat.values;
    layout = flat.layout;
    dds::DiscriminatorWeights msg{};
    msg.version = version;
    msg.updates = 10 * version;
    msg.layout_hash = flat.layout_hash;
    msg.layout = layout.data();
    dds::Borrow(msg.parameters, values);
    writer.Write(msg);
  }
  dds::Node node;
  shaping::DiscriminatorModel model;
  dds::Writer<dds::DiscriminatorWeights> writer;
  std::vector<float> values;
  std::string layout;
};

struct Snapshot {
  uint64_t updates = 0, discriminator_version = 0;
  std::map<std::string, double> extra;
  double Extra(const std::string& k) const {
    auto it = extra.find(k);
    return it == extra.end() ? -1 : it->second;
  }
};

template <typename Pred>
Snapshot WaitFor(dds::Reader<dds::LearnerStats>& reader, Pred pred, std::chrono::seconds timeout) {
  Snapshot last;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    reader.Wait(200ms);
    bool done = false;
    reader.Take([&](const dds::LearnerStats& s) {
      if (done) return;
      last = Snapshot{};
      last.updates = s.updates;
      last.discriminator_version = s.discriminator_version;
      for (const auto& e : dds::View(s.extra)) last.extra[std::string(dds::GetString(e.name))] = e.value;
      done = pred(last);
    });
    if (done) return last;
  }
  return last;
}

double Softplus(double x) { return std::log1p(std::exp(x)); }

TEST(LearnerShapingProcess, FollowsDiscriminatorWeightsAndReportsTheVersionUsed) {
  Cluster c("learner-shaping", "");
  const std::string demos = testing::WriteRandomDemos(c.dir(), 3);
  const std::string yaml = Yaml(demos);
  std::ofstream(c.config(), std::ios::app) << yaml;
  dds::Node node({0, c.run(), "test-observer"});
  dds::Reader<dds::LearnerStats> stats(node);
  c.Start("replay", APPRENTICE_REPLAY_BIN, {});
  c.Start("learner", APPRENTICE_LEARNER_BIN, {});

  // No discriminator yet: training goes on, unshaped, and says so.
  const Snapshot before = WaitFor(stats, [](const Snapshot& s) { return s.Extra("unshaped_updates") >= 20; }, 90s);
  ASSERT_GE(before.Extra("unshaped_updates"), 20) << c.Logs();
  EXPECT_EQ(before.Extra("shaping_active"), 0);
  EXPECT_EQ(before.Extra("shaped_updates"), 0);
  EXPECT_EQ(before.discriminator_version, 0u);
  EXPECT_EQ(before.Extra("discriminator_loads"), 0);
  EXPECT_FLOAT_EQ(before.Extra("lambda1"), kLambda1);

  auto fake = std::make_unique<FakeDiscriminator>(c.run(), Config::FromString(yaml, "test"));
  fake->Publish(3, 2.0f);
  const double bonus3 = Softplus(2.0);
  const Snapshot v3 = WaitFor(
      stats,
      [&](const Snapshot& s) { return s.discriminator_version == 3 && std::abs(s.Extra("mean_bonus") - bonus3) < 1e-4; },
      60s);
  ASSERT_EQ(v3.discriminator_version, 3u) << c.Logs();
  EXPECT_NEAR(v3.Extra("mean_bonus"), bonus3, 1e-4) << c.Logs();
  EXPECT_NEAR(v3.Extra("mean_shaping_term"), kLambda1 * bonus3, 1e-4);
  EXPECT_EQ(v3.Extra("shaping_active"), 1);
  EXPECT_GE(v3.Extra("shaped_updates"), 1);
  EXPECT_EQ(v3.Extra("discriminator_newest_version"), 3);
  EXPECT_EQ(v3.Extra("discriminator_stale"), 0);
  EXPECT_EQ(v3.Extra("discriminator_alive"), 1);
  EXPECT_GE(v3.Extra("discriminator_age_s"), 0);

  // A newer version replaces it at once.
  fake->Publish(4, -1.0f);
  const double bonus4 = Softplus(-1.0);
  const Snapshot v4 = WaitFor(
      stats,
      [&](const Snapshot& s) { return s.discriminator_version == 4 && std::abs(s.Extra("mean_bonus") - bonus4) < 1e-4; },
      60s);
  ASSERT_EQ(v4.discriminator_version, 4u) << c.Logs();
  EXPECT_NEAR(v4.Extra("mean_shaping_term"), kLambda1 * bonus4, 1e-4);
  EXPECT_EQ(v4.Extra("discriminator_loads"), 2);

  // The discriminator goes away: the last weights stay in use, flagged stale.
  fake.reset();
  const Snapshot gone = WaitFor(stats, [](const Snapshot& s) { return s.Extra("discriminator_stale") == 1; }, 40s);
  ASSERT_EQ(gone.Extra("discriminator_stale"), 1) << c.Logs();
  const Snapshot later =
      WaitFor(stats, [&](const Snapshot& s) { return s.updates >= gone.updates + 20; }, 60s);
  EXPECT_GE(later.updates, gone.updates + 20) << c.Logs();
  EXPECT_EQ(later.discriminator_version, 4u);
  EXPECT_EQ(later.Extra("shaping_active"), 1);
  EXPECT_NEAR(later.Extra("mean_bonus"), bonus4, 1e-4);

  ASSERT_EQ(c.Stop("learner"), 0) << c.Logs();
  const std::string log = testing::ReadText(c.Log("learner"));
  EXPECT_NE(log.find("unshaped rewards until the first arrive"), std::string::npos) << log;
  EXPECT_NE(log.find("shaping on"), std::string::npos) << log;
  EXPECT_NE(log.find("training goes on"), std::string::npos) << log;
}

}  // namespace
}  // namespace apprentice::learner
