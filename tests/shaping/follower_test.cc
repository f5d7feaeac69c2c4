#include <gtest/gtest.h>

#include <chrono>
#include <memory>
#include <thread>
#include <vector>

#include "core/dds/node.h"
#include "core/dds/sequence.h"
#include "core/dds/writer.h"
#include "core/nets/serialisation.h"
#include "core/shaping/discriminator_follower.h"
#include "tests/common/subprocess.h"

namespace apprentice::shaping {
namespace {

using namespace std::chrono_literals;

envs::EnvSpec Spec() {
  envs::EnvSpec s;
  s.obs_dim = 3;
  s.act_dim = 1;
  s.act_low = {-1.0f};
  s.act_high = {1.0f};
  return s;
}

// A stand-in discriminator server: publishes the weights of its own model.
struct FakeServer {
  FakeServer(const std::string& run, uint64_t seed, const Config& config = Config())
      : node({0, run, "discriminator"}),
        model(ReadDiscriminatorSpec(config, Spec()), Spec(), seed),
        writer(node) {}
  void Publish(uint64_t version) {
    const nets::FlatWeights flat = nets::ExportWeights(model.net().parameters());
    values = flat.values;
    layout = flat.layout;
    dds::DiscriminatorWeights msg{};
    msg.version = version;
    msg.updates = version * 10;
    msg.layout_hash = flat.layout_hash;
    msg.layout = layout.data();
    dds::Borrow(msg.parameters, values);
    writer.Write(msg);
  }
  dds::Node node;
  DiscriminatorModel model;
  dds::Writer<dds::DiscriminatorWeights> writer;
  std::vector<float> values;
  std::string layout;
};

bool PollUntil(DiscriminatorFollower& f, uint64_t version, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    f.Poll();
    if (f.has_weights() && f.version() == version) return true;
    std::this_thread::sleep_for(10ms);
  }
  return false;
}

float Logit(DiscriminatorModel& m) {
  nets::Matrix obs = nets::Matrix::Constant(3, 1, 0.3f), act = nets::Matrix::Constant(1, 1, 0.2f);
  return m.Logits(obs, act)(0);
}

TEST(DiscriminatorFollower, KeepsTheLastWeightsWhenTheServerDiesAndTakesNewOnes) {
  const std::string run = testing::UniqueRunId("follower");
  dds::Node learner({0, run, "learner"});
  DiscriminatorModel model(ReadDiscriminatorSpec(Config(), Spec()), Spec(), 99);
  DiscriminatorFollower follower(learner, model, {/*stale_after_s=*/60.0});
  EXPECT_FALSE(follower.Poll());
  EXPECT_FALSE(follower.has_weights());
  EXPECT_FALSE(follower.stale());

  auto server = std::make_unique<FakeServer>(run, 1);
  server->Publish(1);
  server->Publish(2);
  ASSERT_TRUE(PollUntil(follower, 2, 5s)) << follower.Describe();
  EXPECT_EQ(follower.updates(), 20u);
  const float served = Logit(server->model);
  EXPECT_FLOAT_EQ(Logit(model), served);
  EXPECT_TRUE(follower.alive());
  EXPECT_FALSE(follower.stale());

  server.reset();  // the discriminator process dies
  const auto deadline = std::chrono::steady_clock::now() + 5s;
  while (follower.alive() && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(10ms);
  EXPECT_FALSE(follower.alive());
  EXPECT_TRUE(follower.stale());
  EXPECT_FALSE(follower.Poll());
  EXPECT_EQ(follower.version(), 2u);
  EXPECT_FLOAT_EQ(Logit(model), served);  // the last weights stay
  EXPECT_NE(follower.Describe().find("gone"), std::string::npos);

  FakeServer restarted(run, 2);  // a new incarnation counts versions from 1 again
  restarted.Publish(1);
  ASSERT_TRUE(PollUntil(follower, 1, 5s)) << follower.Describe();
  EXPECT_FLOAT_EQ(Logit(model), Logit(restarted.model));
  EXPECT_NE(Logit(model), served);
  EXPECT_TRUE(follower.alive());
  EXPECT_EQ(follower.loads(), 2u);
}

TEST(DiscriminatorFollower, RejectsWeightsOfAnotherLayout) {
  const std::string run = testing::UniqueRunId("follower-layout");
  dds::Node learner({0, run, "learner"});
  DiscriminatorModel model(ReadDiscriminatorSpec(Config(), Spec()), Spec(), 99);
  DiscriminatorFollower follower(learner, model);
  FakeServer server(run, 1, Config::FromString("discriminator: {hidden: [7]}", "t"));
  const auto deadline = std::chrono::steady_clock::now() + 5s;
  while (follower.rejected() == 0 && std::chrono::steady_clock::now() < deadline) {
    server.Publish(1);
    std::this_thread::sleep_for(20ms);
    follower.Poll();
  }
  EXPECT_GE(follower.rejected(), 1u);
  EXPECT_FALSE(follower.has_weights());
}

}  // namespace
}  // namespace apprentice::shaping
