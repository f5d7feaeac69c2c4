// POfD shaping in the DDPGfD learner: the sequence shaper rewrites exactly the stored steps'
// rewards (hand-computed with a known one-unit discriminator, actions clipped to the task's
// bounds), and the agent's 1-step and n-step targets (and priorities) are computed from the
// rewritten rewards. Plus the learner.shaping.* keys of the ddpg family.
#include <gtest/gtest.h>

#include <cmath>

#include "core/common/error.h"
#include "core/shaping/discriminator_model.h"
#include "learner/ddpgfd/agent.h"
#include "learner/ddpgfd/sequence_shaping.h"
#include "learner/ddpgfd/settings.h"
#include "tests/learner/test_util.h"

namespace apprentice::learner::ddpgfd {
namespace {

using learner::testing::RandomBatch;
using learner::testing::SmallPolicy;
using learner::testing::SmallSettings;

constexpr int kObs = 3, kAct = 1;
// The known discriminator: one tanh unit, l(s, a) = v·tanh(w·[s; clip(a, ±1)] + c) + d.
constexpr float kW[4] = {0.5f, -0.3f, 0.2f, 0.8f}, kC = 0.1f, kV = 2.0f, kD = -0.5f;

envs::EnvSpec Spec() {
  envs::EnvSpec s;
  s.obs_dim = kObs;
  s.act_dim = kAct;
  s.act_low = {-1.0f};
  s.act_high = {1.0f};
  return s;
}

nets::MatrixMap Tensor(nets::Parameters& p, const std::string& name) {
  for (size_t i = 0; i < p.layout().tensors().size(); ++i)
    if (p.layout().tensor(static_cast<int>(i)).name == name) return p.tensor(static_cast<int>(i));
  throw Error(ErrorCode::kInvalidArgument, "no tensor " + name);
}

// A model whose weights are the known ones (normaliser without statistics: identity).
shaping::DiscriminatorModel KnownModel() {
  const Config cfg = Config::FromString("discriminator: {hidden: [1], activation: tanh}", "test");
  shaping::DiscriminatorModel m(shaping::ReadDiscriminatorSpec(cfg, Spec()), Spec(), 3);
  nets::Parameters& p = m.net().parameters();
  EXPECT_EQ(p.size(), 4 + 1 + 1 + 1);
  for (int i = 0; i < 4; ++i) Tensor(p, "d.l0.w")(0, i) = kW[i];
  Tensor(p, "d.l0.b")(0, 0) = kC;
  Tensor(p, "d.l1.w")(0, 0) = kV;
  Tensor(p, "d.l1.b")(0, 0) = kD;
  return m;
}

double HandLogit(const float* s, float a) {
  const double ac = std::clamp(a, -1.0f, 1.0f);
  return kV * std::tanh(kW[0] * s[0] + kW[1] * s[1] + kW[2] * s[2] + kW[3] * ac + kC) + kD;
}
double HandNegLogD(double l) { return std::log1p(std::exp(l)); }  // −log(1 − σ(l)) = softplus(l)

// The rewards shaping must produce: w·r + λ1·softplus(l(s_bk, a_bk)) for k < lengths[b], the
// input unchanged past them.
std::vector<float> HandShaped(const replay::SampleBatch& batch, const std::vector<float>& in,
                              float w, float lambda1) {
  std::vector<float> out = in;
  const uint32_t L = batch.sequence_length, n = L - 1;
  for (uint32_t b = 0; b < batch.batch_size; ++b)
    for (uint32_t k = 0; k < batch.lengths[b]; ++k) {
      const float* s = batch.observations.data() + (size_t{b} * L + k) * kObs;
      const float a = batch.actions[size_t{b} * n + k];
      out[size_t{b} * n + k] =
          static_cast<float>(w * in[size_t{b} * n + k] + lambda1 * HandNegLogD(HandLogit(s, a)));
    }
  return out;
}

replay::SampleBatch Batch(uint32_t b, uint64_t seed) {
  replay::SampleBatch batch = RandomBatch(b, 4, kObs, kAct, seed);
  // Some actions outside the task's bounds: the discriminator must see them clipped.
  for (size_t i = 0; i < batch.actions.size(); i += 3) batch.actions[i] *= 3.0f;
  return batch;
}

TEST(SequenceShaping, RewritesExactlyTheStoredStepsWithTheKnownDiscriminator) {
  shaping::DiscriminatorModel model = KnownModel();
  SequenceShaper shaper(model);
  const replay::SampleBatch batch = Batch(9, 11);
  const uint32_t n = batch.sequence_length - 1;
  std::vector<float> rewards = batch.rewards;
  // Padding carries a marker the shaper must not touch.
  for (uint32_t b = 0; b < batch.batch_size; ++b)
    for (uint32_t k = batch.lengths[b]; k < n; ++k) rewards[size_t{b} * n + k] = 99.0f;
  const std::vector<float> expected = HandShaped(batch, rewards, 0.5f, 0.3f);
  const SequenceShapingReport& rep = shaper.Shape(batch, {0.5f, 0.3f}, rewards);
  uint64_t steps = 0, changed = 0;
  double bonus = 0;
  for (uint32_t b = 0; b < batch.batch_size; ++b) {
    for (uint32_t k = 0; k < n; ++k) {
      const size_t i = size_t{b} * n + k;
      EXPECT_NEAR(rewards[i], expected[i], 1e-5) << "sequence " << b << " step " << k;
      if (k >= batch.lengths[b]) {
        EXPECT_EQ(rewards[i], 99.0f);
      } else {
        ++steps;
        changed += rewards[i] != batch.rewards[i];
        const float* s = batch.observations.data() + (size_t{b} * batch.sequence_length + k) * kObs;
        bonus += HandNegLogD(HandLogit(s, batch.actions[i]));
      }
    }
  }
  EXPECT_EQ(changed, steps);
  EXPECT_EQ(rep.steps, steps);
  EXPECT_NEAR(rep.mean_bonus, bonus / steps, 1e-5);
  EXPECT_NEAR(rep.mean_term, 0.3 * bonus / steps, 1e-5);

  // λ1 = 0, w_env = 1: the rewards stay as they are.
  std::vector<float> same = batch.rewards;
  shaper.Shape(batch, {1.0f, 0.0f}, same);
  for (size_t i = 0; i < same.size(); ++i) EXPECT_FLOAT_EQ(same[i], batch.rewards[i]);

  // Without weights: w_env·r on the stored steps only.
  std::vector<float> weighted = rewards;
  WeightEnvRewards(batch, 2.0f, weighted);
  for (uint32_t b = 0; b < batch.batch_size; ++b)
    for (uint32_t k = 0; k < n; ++k) {
      const size_t i = size_t{b} * n + k;
      EXPECT_FLOAT_EQ(weighted[i], k < batch.lengths[b] ? 2.0f * rewards[i] : 99.0f);
    }

  std::vector<float> short_rewards(3);
  EXPECT_THROW(shaper.Shape(batch, {1.0f, 0.3f}, short_rewards), Error);
}

TEST(SequenceShaping, AgentTargetsAndPrioritiesUseTheRewrittenRewards) {
  DdpgfdSettings s = SmallSettings();  // n = 3, λ_n = 0.7: both losses on
  const policy::PolicyConfig p = SmallPolicy(kObs, kAct);
  const replay::SampleBatch batch = Batch(s.batch_size, 23);
  const float gamma = s.gamma, lambda1 = 0.4f;
  shaping::DiscriminatorModel model = KnownModel();
  SequenceShaper shaper(model);

  DdpgfdAgent shaped(s, p, 5), plain(s, p, 5), fed(s, p, 5);
  int calls = 0;
  shaped.set_reward_rewriter([&](const replay::SampleBatch& b, std::vector<float>& r) {
    ++calls;
    shaper.Shape(b, {1.0f, lambda1}, r);
  });
  // `fed` gets a batch whose stored rewards already are the hand-shaped ones.
  replay::SampleBatch hand = batch;
  hand.rewards = HandShaped(batch, batch.rewards, 1.0f, lambda1);

  shaped.Update(batch, UpdateMode::kTrain);
  plain.Update(batch, UpdateMode::kTrain);
  fed.Update(hand, UpdateMode::kTrain);
  EXPECT_EQ(calls, 1);

  const uint32_t n = batch.sequence_length - 1;
  for (size_t i = 0; i < hand.rewards.size(); ++i) {
    if (i % n < batch.lengths[i / n]) {
      EXPECT_NEAR(shaped.target_rewards()[i], hand.rewards[i], 1e-5) << i;
    }
  }
  for (uint32_t b = 0; b < s.batch_size; ++b) {
    // Same networks before the update: the targets differ by exactly the shaping of the rewards
    // they sum, y1 by λ1·(−log D) of step 0, yn by Σ_{i<m} γ^i λ1·(−log D) of its steps.
    const float* r_hand = hand.rewards.data() + size_t{b} * n;
    const float* r_env = batch.rewards.data() + size_t{b} * n;
    double d1 = r_hand[0] - r_env[0], dn = 0, g = 1;
    for (uint32_t k = 0; k < batch.lengths[b]; ++k, g *= gamma) dn += g * (r_hand[k] - r_env[k]);
    ASSERT_GT(d1, 0.0);  // −log D > 0: shaping changed the target
    EXPECT_NEAR(shaped.targets_1()[b] - plain.targets_1()[b], d1, 1e-4) << b;
    EXPECT_NEAR(shaped.targets_n()[b] - plain.targets_n()[b], dn, 1e-4) << b;
    EXPECT_NEAR(shaped.targets_1()[b], fed.targets_1()[b], 1e-5) << b;
    EXPECT_NEAR(shaped.targets_n()[b], fed.targets_n()[b], 1e-5) << b;
    EXPECT_NEAR(shaped.priorities()[b], fed.priorities()[b], 1e-4 * (1 + fed.priorities()[b])) << b;
  }
  EXPECT_NE(shaped.priorities(), plain.priorities());
  // The batch itself is never modified.
  EXPECT_EQ(batch.rewards, RandomBatch(s.batch_size, 4, kObs, kAct, 23).rewards);

  // And the next update too: the rewriter runs before the targets of every update.
  shaped.Update(batch, UpdateMode::kPretrainCritic);
  EXPECT_EQ(calls, 2);
}

TEST(SequenceShaping, LearnerShapingKeys) {
  const auto read = [](const std::string& learner) {
    return ReadDdpgfdSettings(Config::FromString(
        "run: {name: t}\ntask: {name: inverted-pendulum}\nalgorithm: ddpgfd\nlearner: {" + learner +
            "}\n",
        "test.yaml"));
  };
  EXPECT_FALSE(read("").shaping.uses_discriminator());  // off unless asked for
  const DdpgfdSettings on = read("shaping: {lambda1: 0.2}, discriminator_stale_s: 5");
  EXPECT_TRUE(on.shaping.uses_discriminator());
  EXPECT_FLOAT_EQ(on.shaping.At(0).lambda1, 0.2f);
  EXPECT_FLOAT_EQ(on.shaping.At(0).env_weight, 1.0f);
  EXPECT_DOUBLE_EQ(on.discriminator_stale_s, 5.0);
  const DdpgfdSettings sched =
      read("shaping: {lambda1: 0.2, schedule: linear, lambda1_final: 0, schedule_steps: 100}");
  EXPECT_NEAR(sched.shaping.At(50).lambda1, 0.1f, 1e-6);
  try {
    read("shaping: {lambda1: -1}");
    FAIL() << "negative lambda1 accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kConfig);
    EXPECT_NE(std::string(e.what()).find("learner.shaping.lambda1"), std::string::npos);
  }
  EXPECT_THROW(read("discriminator_stale_s: 0"), Error);
}

}  // namespace
}  // namespace apprentice::learner::ddpgfd
