#include <gtest/gtest.h>

#include <cmath>

#include "actor/actor_settings.h"
#include "actor/chunk_assembler.h"
#include "actor/exploration.h"
#include "core/common/error.h"
#include "core/dds/validation.h"

namespace apprentice::actor {
namespace {

envs::StepResult Step(double r, bool terminated = false, bool truncated = false) {
  envs::StepResult s;
  s.reward = r;
  s.dense_reward = 10 * r;
  s.terminated = terminated;
  s.truncated = truncated;
  return s;
}

TEST(ChunkAssemblerTest, BoundariesCarryFinalObservations) {
  // obs_dim 2, act_dim 1, T = 4. Env 0: steps s0..s2 then termination, then a new episode.
  ChunkAssembler a(1, 2, 1, 4, false);
  std::vector<float> o0{0, 0}, o1{1, 1}, o2{2, 2}, final_obs{9, 9}, r0{5, 5}, r1{6, 6};
  std::vector<float> act{0.5f};
  a.Record(0, o0, act, 0, Step(1), true, o1);
  a.Record(0, o1, act, 0, Step(2), false, o2);
  a.Record(0, o2, act, 0, Step(3, true), false, final_obs);  // ends: next is the final obs
  a.Record(0, r0, act, 0, Step(4), true, r1);                 // new episode from reset obs r0
  ASSERT_TRUE(a.Full(0));
  ChunkData& c = a.Finish(0, 7);
  EXPECT_EQ(c.policy_version, 7u);
  EXPECT_EQ(c.steps(), 4);
  EXPECT_EQ(c.boundary_steps, (std::vector<uint32_t>{2, 3}));
  EXPECT_EQ(c.boundary_next_observations, (std::vector<float>{9, 9, 6, 6}));
  EXPECT_EQ(c.flags[0], apprentice_msg_kStepFirst);
  EXPECT_EQ(c.flags[2], apprentice_msg_kStepTerminated);
  EXPECT_EQ(c.flags[3], apprentice_msg_kStepFirst);
  EXPECT_EQ(c.dense_rewards[2], 30.0f);
  // The message it makes passes the receivers' validation.
  dds::TrajectoryChunk msg{};
  FillChunkMessage(c, msg);
  dds::ValidationLimits limits;
  limits.obs_dim = 2;
  limits.act_dim = 1;
  EXPECT_FALSE(dds::CheckContent(msg, limits));
  a.Restart(0);
  EXPECT_TRUE(a.Empty(0));
}

TEST(ChunkAssemblerTest, TruncationAtTheLastStepIsNotListedTwice) {
  ChunkAssembler a(2, 1, 1, 2, true);
  std::vector<float> o{0}, n{1}, act{0};
  a.Record(1, o, act, -0.5f, Step(0), true, n);
  a.Record(1, n, act, -0.25f, Step(0, false, true), false, std::vector<float>{2});
  ChunkData& c = a.Finish(1, 1);
  EXPECT_EQ(c.env_index, 1u);
  EXPECT_EQ(c.boundary_steps, (std::vector<uint32_t>{1}));
  EXPECT_EQ(c.boundary_next_observations, (std::vector<float>{2}));
  EXPECT_EQ(c.log_probs, (std::vector<float>{-0.5f, -0.25f}));
  EXPECT_EQ(c.flags[1], apprentice_msg_kStepTruncated);
  EXPECT_TRUE(a.Empty(0));
}

TEST(ExplorationTest, NoiseScaleSpreadsGeometrically) {
  EXPECT_DOUBLE_EQ(NoiseScaleForActor(0.4, 8, 0, 4), 0.4);
  EXPECT_DOUBLE_EQ(NoiseScaleForActor(0.4, 8, 3, 4), 0.05);
  EXPECT_NEAR(NoiseScaleForActor(0.4, 8, 1, 4), 0.2, 1e-12);
  EXPECT_DOUBLE_EQ(NoiseScaleForActor(0.3, 8, 0, 1), 0.3);
}

TEST(ExplorationTest, NoiseStaysInBoundsAndHasTheConfiguredScale) {
  std::mt19937_64 rng(3);
  ExplorationNoise g(NoiseType::kGaussian, 0.2, 0.15, 1000, {-2.0f}, {2.0f});
  std::vector<float> a(1000, 0.0f);
  g.Apply(a, rng);
  double sum2 = 0;
  for (float x : a) {
    EXPECT_GE(x, -2.0f);
    EXPECT_LE(x, 2.0f);
    sum2 += x * x;
  }
  // σ · half-range = 0.2 · 2 = 0.4.
  EXPECT_NEAR(std::sqrt(sum2 / a.size()), 0.4, 0.04);
  ExplorationNoise none(NoiseType::kNone, 0.2, 0.15, 3, {-1.0f}, {1.0f});
  std::vector<float> b{0.1f, 0.2f, 5.0f};
  none.Apply(b, rng);
  EXPECT_EQ(b, (std::vector<float>{0.1f, 0.2f, 1.0f}));  // only clipped
}

TEST(ActorSettingsTest, BadFieldsNameTheField) {
  Config c = Config::FromString("task: {name: hopper}\nactor: {envs: 0}\n", "a.yaml");
  try {
    ReadActorSettings(c);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("a.yaml: field 'actor.envs'"), std::string::npos) << e.what();
  }
  Config d = Config::FromString("task: {name: hopper}\nactor: {noise: {type: pink}}\n", "b.yaml");
  EXPECT_THROW(ReadActorSettings(d), Error);
  Config ok = Config::FromString("task: {name: hopper}\n", "c.yaml");
  EXPECT_EQ(ReadActorSettings(ok).num_envs, 8);
}

}  // namespace
}  // namespace apprentice::actor
