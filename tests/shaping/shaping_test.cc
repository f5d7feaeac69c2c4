#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "core/common/error.h"
#include "core/dds/sequence.h"
#include "core/nets/serialisation.h"
#include "core/shaping/discriminator_model.h"
#include "core/shaping/reward_shaping.h"

namespace apprentice::shaping {
namespace {

// −log(1 − σ(l)) in long double, straight from the definition (only for moderate l).
double Reference(double l) {
  const long double d_policy = 1.0L - 1.0L / (1.0L + std::exp(-static_cast<long double>(l)));
  return static_cast<double>(-std::log(d_policy));
}

TEST(RewardShaping, MatchesTheFormulaOnABatch) {
  const std::vector<float> rewards{0.0f, 1.0f, 0.0f, -2.0f, 5.0f, 0.0f};
  const std::vector<float> logits{0.0f, 2.5f, -3.0f, 10.0f, -0.7f, 30.0f};
  std::vector<float> out(rewards.size());
  const ShapingTerms terms{1.0f, 0.1f};
  ShapeRewards(rewards, logits, terms, out);
  for (size_t i = 0; i < rewards.size(); ++i) {
    const double expected = rewards[i] + 0.1 * Reference(logits[i]);
    EXPECT_NEAR(out[i], expected, 1e-5 * (1 + std::abs(expected))) << i;
  }
  // l = 0: D_w = 1/2, bonus λ1·log 2.
  EXPECT_NEAR(out[0], 0.1 * std::log(2.0), 1e-7);
}

TEST(RewardShaping, HugeLogitsStayFiniteAndExact) {
  const std::vector<float> rewards{1.0f, 1.0f, 1.0f, 1.0f, 1.0f, 1.0f};
  const float max = std::numeric_limits<float>::max();
  const std::vector<float> logits{1e30f, -1e30f, 1e4f, -1e4f, max, -max};
  std::vector<float> out(rewards.size());
  ShapeRewards(rewards, logits, {1.0f, 0.5f}, out);
  for (float v : out) EXPECT_TRUE(std::isfinite(v));
  EXPECT_FLOAT_EQ(out[0], 1.0f + 0.5f * 1e30f);  // softplus(l) = l for huge l
  EXPECT_FLOAT_EQ(out[1], 1.0f);                 // D_w → 1: no bonus
  EXPECT_FLOAT_EQ(out[2], 1.0f + 0.5f * 1e4f);
  EXPECT_FLOAT_EQ(out[3], 1.0f);
  EXPECT_FLOAT_EQ(out[4], 1.0f + 0.5f * max);
  EXPECT_FLOAT_EQ(out[5], 1.0f);
  EXPECT_FLOAT_EQ(NegLogDw(-1e30f), 0.0f);
  EXPECT_GE(NegLogDw(-80.0f), 0.0f);
}

TEST(RewardShaping, RewardsExpertLikePairsMore) {
  // A larger expert logit (more demonstration-like) must never earn less.
  float previous = -1;
  for (float l = -20; l <= 20; l += 0.5f) {
    const float bonus = NegLogDw(l);
    EXPECT_GT(bonus, previous) << l;
    previous = bonus;
  }
}

TEST(RewardShaping, GailTermsDropTheEnvironmentReward) {
  const std::vector<float> rewards{100.0f, -100.0f};
  const std::vector<float> logits{1.0f, -1.0f};
  std::vector<float> out(2);
  ShapeRewards(rewards, logits, {0.0f, 1.0f}, out);
  EXPECT_NEAR(out[0], Reference(1.0), 1e-6);
  EXPECT_NEAR(out[1], Reference(-1.0), 1e-6);
  // λ1 = 0 is plain RL: rewards pass through unchanged, logits ignored (even infinite ones).
  const std::vector<float> wild{std::numeric_limits<float>::infinity(), 0.0f};
  ShapeRewards(rewards, wild, {1.0f, 0.0f}, out);
  EXPECT_EQ(out[0], 100.0f);
  EXPECT_EQ(out[1], -100.0f);
}

TEST(RewardShaping, InPlaceAndLengthChecks) {
  std::vector<float> r{1.0f, 2.0f};
  const std::vector<float> l{0.0f, 0.0f};
  ShapeRewards(r, l, {2.0f, 1.0f}, r);
  EXPECT_NEAR(r[0], 2.0 + std::log(2.0), 1e-6);
  EXPECT_NEAR(r[1], 4.0 + std::log(2.0), 1e-6);
  std::vector<float> out(3);
  EXPECT_THROW(ShapeRewards(r, l, {}, out), Error);
}

TEST(Lambda1Schedule, ConstantLinearExponential) {
  Lambda1Schedule c{ScheduleKind::kConstant, 0.1f, 0.0f, 100};
  EXPECT_FLOAT_EQ(c.Value(0), 0.1f);
  EXPECT_FLOAT_EQ(c.Value(1000), 0.1f);
  Lambda1Schedule lin{ScheduleKind::kLinear, 1.0f, 0.0f, 100};
  EXPECT_FLOAT_EQ(lin.Value(0), 1.0f);
  EXPECT_FLOAT_EQ(lin.Value(25), 0.75f);
  EXPECT_FLOAT_EQ(lin.Value(100), 0.0f);
  EXPECT_FLOAT_EQ(lin.Value(1000), 0.0f);
  Lambda1Schedule e{ScheduleKind::kExponential, 1.0f, 0.01f, 100};
  EXPECT_NEAR(e.Value(50), 0.1f, 1e-6);
  EXPECT_NEAR(e.Value(100), 0.01f, 1e-7);
  EXPECT_NEAR(e.Value(500), 0.01f, 1e-7);
}

TEST(ShapingSettings, ReadsDefaultsAndRejectsBadValues) {
  Config c = Config::FromString(
      "learner: {shaping: {lambda1: 0.2, schedule: linear, lambda1_final: 0.05, "
      "schedule_steps: 1000}}",
      "test.yaml");
  const ShapingSettings s = ReadShapingSettings(c.Section("learner"));
  EXPECT_FLOAT_EQ(s.lambda1.initial, 0.2f);
  EXPECT_FLOAT_EQ(s.At(500).lambda1, 0.125f);
  EXPECT_FLOAT_EQ(s.env_weight, 1.0f);
  EXPECT_TRUE(s.uses_discriminator());

  const ShapingSettings gail = ReadShapingSettings(Config().Section("learner"), 1.0f, 0.0f);
  EXPECT_FLOAT_EQ(gail.At(0).lambda1, 1.0f);
  EXPECT_FLOAT_EQ(gail.env_weight, 0.0f);
  EXPECT_FALSE(ReadShapingSettings(Config().Section("learner")).uses_discriminator());

  for (const char* bad :
       {"learner: {shaping: {lambda1: -1}}", "learner: {shaping: {schedule: cosine}}",
        "learner: {shaping: {schedule: exponential, lambda1: 0.1, lambda1_final: 0}}",
        "learner: {shaping: {lambda1: lots}}"}) {
    try {
      ReadShapingSettings(Config::FromString(bad, "bad.yaml").Section("learner"));
      ADD_FAILURE() << "accepted " << bad;
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::kConfig);
      EXPECT_NE(std::string(e.what()).find("bad.yaml"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("learner.shaping"), std::string::npos) << e.what();
    }
  }
}

envs::EnvSpec Spec(int obs, int act, bool discrete = false) {
  envs::EnvSpec s;
  s.name = "test";
  s.obs_dim = obs;
  s.act_dim = act;
  s.act_low.assign(act, -1.0f);
  s.act_high.assign(act, 1.0f);
  s.discrete = discrete;
  s.num_actions = discrete ? 2 : 0;
  return s;
}

TEST(DiscriminatorModel, PreparesInputsByClippingAndBinningActions) {
  const envs::EnvSpec spec = Spec(2, 1);
  DiscriminatorModel m(ReadDiscriminatorSpec(Config(), spec), spec, 1);
  nets::Matrix obs(2, 3), act(1, 3), out;
  obs << 1, 2, 3, 4, 5, 6;
  act << -7.0f, 0.25f, 3.0f;
  m.PrepareInput(obs, act, out);
  ASSERT_EQ(out.rows(), 3);
  EXPECT_EQ(out(0, 1), 2.0f);
  EXPECT_EQ(out(2, 0), -1.0f);
  EXPECT_EQ(out(2, 1), 0.25f);
  EXPECT_EQ(out(2, 2), 1.0f);

  const envs::EnvSpec discrete = Spec(2, 1, true);
  DiscriminatorModel d(ReadDiscriminatorSpec(Config(), discrete), discrete, 1);
  d.PrepareInput(obs, act, out);
  EXPECT_EQ(out(2, 0), envs::DiscreteToContinuous(0, 2));
  EXPECT_EQ(out(2, 1), envs::DiscreteToContinuous(1, 2));
  EXPECT_EQ(out(2, 2), envs::DiscreteToContinuous(1, 2));
}

TEST(DiscriminatorModel, LoadsWeightsAndNormaliserFromAMessage) {
  const envs::EnvSpec spec = Spec(3, 2);
  Config c = Config::FromString("discriminator: {hidden: [8], activation: relu}", "t.yaml");
  DiscriminatorModel source(ReadDiscriminatorSpec(c, spec), spec, 7);
  DiscriminatorModel target(ReadDiscriminatorSpec(c, spec), spec, 8);
  nets::Matrix data = nets::Matrix::Random(5, 50) * 3.0f;
  source.normaliser().Update(data);
  nets::Matrix obs = nets::Matrix::Random(3, 4), act = nets::Matrix::Random(2, 4) * 0.5f;
  const nets::RowVector expected = source.Logits(obs, act);
  ASSERT_GT((target.Logits(obs, act) - expected).cwiseAbs().maxCoeff(), 1e-4f);

  const nets::FlatWeights flat = nets::ExportWeights(source.net().parameters());
  const nets::NormaliserState state = source.normaliser().state();
  std::vector<float> values = flat.values, mean = state.mean, var = state.var;
  std::string layout = flat.layout;
  dds::DiscriminatorWeights msg{};
  msg.version = 3;
  msg.layout_hash = flat.layout_hash;
  msg.layout = layout.data();
  dds::Borrow(msg.parameters, values);
  dds::Borrow(msg.input_mean, mean);
  dds::Borrow(msg.input_var, var);
  msg.input_count = state.count;
  target.Load(msg);
  EXPECT_LT((target.Logits(obs, act) - expected).cwiseAbs().maxCoeff(), 1e-5f);

  DiscriminatorModel other(ReadDiscriminatorSpec(Config(), spec), spec, 1);  // [100, 100] tanh
  EXPECT_THROW(other.Load(msg), Error);
}

TEST(DiscriminatorModel, RejectsBadConfig) {
  const envs::EnvSpec spec = Spec(3, 2);
  EXPECT_THROW(ReadDiscriminatorSpec(Config::FromString("discriminator: {hidden: []}", "x"), spec),
               Error);
  EXPECT_THROW(
      ReadDiscriminatorSpec(Config::FromString("discriminator: {activation: swish}", "x"), spec),
      Error);
}

}  // namespace
}  // namespace apprentice::shaping

namespace apprentice::shaping {
namespace {

TEST(ShapingSettings, AlgorithmDefaults) {
  auto For = [](const char* algorithm) {
    return ReadShapingSettingsFor(Config::FromString(std::string("algorithm: ") + algorithm, "t"));
  };
  EXPECT_FLOAT_EQ(For("pofd-ppo").At(0).lambda1, 0.1f);
  EXPECT_FLOAT_EQ(For("pofd-trpo").At(0).lambda1, 0.1f);
  EXPECT_FLOAT_EQ(For("ppo").At(0).lambda1, 0.0f);
  EXPECT_FLOAT_EQ(For("trpo").At(0).lambda1, 0.0f);
  EXPECT_FLOAT_EQ(For("gail").At(0).lambda1, 1.0f);
  EXPECT_FLOAT_EQ(For("gail").env_weight, 0.0f);
  EXPECT_FLOAT_EQ(For("pofd-ppo").env_weight, 1.0f);
  const auto overridden = ReadShapingSettingsFor(
      Config::FromString("algorithm: pofd-ppo\nlearner: {shaping: {lambda1: 0.3}}", "t"));
  EXPECT_FLOAT_EQ(overridden.At(0).lambda1, 0.3f);
}

}  // namespace
}  // namespace apprentice::shaping
