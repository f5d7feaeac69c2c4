// Adam and SGD against hand-computed steps, gradient clipping, L2, Polyak, optimiser state.
#include "core/nets/optimiser.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/common/error.h"
#include "core/nets/critic.h"
#include "core/nets/losses.h"
#include "tests/nets/gradient_check.h"

namespace apprentice::nets {
namespace {

Parameters TwoParams(float a, float b) {
  Layout layout;
  layout.Add("x", 2, 1);
  Parameters p(layout);
  p.values() << a, b;
  return p;
}

TEST(AdamTest, MatchesHandComputedSteps) {
  Parameters p = TwoParams(1.0f, -2.0f);
  Adam adam(p.layout(), {.learning_rate = 0.1f});
  p.grads() << 0.5f, -0.1f;
  adam.Step(p);
  // Step 1: m_hat = g and v_hat = g^2, so each parameter moves by lr * sign(g).
  EXPECT_NEAR(p.values()(0), 0.900000002, 1e-6);
  EXPECT_NEAR(p.values()(1), -1.900000010, 1e-6);
  EXPECT_NEAR(adam.first_moment()(0), 0.05, 1e-7);
  EXPECT_NEAR(adam.second_moment()(1), 1e-5, 1e-9);  // float32 (1 - beta2)
  p.grads() << 0.2f, 0.3f;
  adam.Step(p);
  // Step 2: m = [0.065, 0.021], v = [2.8975e-4, 9.999e-5], bias corrections 0.19 and 0.001999.
  EXPECT_NEAR(p.values()(0), 0.810142484, 2e-6);
  EXPECT_NEAR(p.values()(1), -1.949418991, 2e-6);
  EXPECT_EQ(adam.step(), 2);
}

TEST(AdamTest, WeightDecayIsAddedToTheGradient) {
  Parameters p = TwoParams(1.0f, -2.0f);
  Adam adam(p.layout(), {.learning_rate = 0.1f, .weight_decay = 0.1f});
  p.grads() << 0.5f, -0.1f;  // effective gradients 0.6 and -0.3
  adam.Step(p);
  EXPECT_NEAR(p.values()(0), 0.9, 1e-6);
  EXPECT_NEAR(p.values()(1), -1.9, 1e-6);
  EXPECT_NEAR(adam.first_moment()(0), 0.06, 1e-7);
  EXPECT_NEAR(adam.first_moment()(1), -0.03, 1e-7);
}

TEST(SgdTest, PlainAndMomentumSteps) {
  Parameters p = TwoParams(1.0f, -2.0f);
  Sgd sgd(p.layout(), {.learning_rate = 0.5f});
  p.grads() << 0.2f, -0.4f;
  sgd.Step(p);
  EXPECT_FLOAT_EQ(p.values()(0), 0.9f);
  EXPECT_FLOAT_EQ(p.values()(1), -1.8f);

  Parameters q = TwoParams(1.0f, 0.0f);
  Sgd momentum(q.layout(), {.learning_rate = 0.1f, .momentum = 0.9f, .weight_decay = 0.5f});
  q.grads() << 1.0f, 1.0f;
  momentum.Step(q);  // v = g + 0.5 theta = [1.5, 1]; theta = [0.85, -0.1]
  EXPECT_FLOAT_EQ(q.values()(0), 0.85f);
  EXPECT_FLOAT_EQ(q.values()(1), -0.1f);
  momentum.Step(q);  // v = 0.9 v + g + 0.5 theta = [2.775, 1.85]; theta = [0.5725, -0.285]
  EXPECT_FLOAT_EQ(q.values()(0), 0.5725f);
  EXPECT_FLOAT_EQ(q.values()(1), -0.285f);
}

TEST(ClipGradNormTest, ScalesOnlyWhenAboveTheBound) {
  Parameters a = TwoParams(0, 0), b = TwoParams(0, 0);
  a.grads() << 3.0f, 0.0f;
  b.grads() << 0.0f, 4.0f;
  EXPECT_FLOAT_EQ(ClipGradNorm({&a, &b}, 10.0f), 5.0f);
  EXPECT_FLOAT_EQ(a.grads()(0), 3.0f);  // under the bound: unchanged
  EXPECT_FLOAT_EQ(ClipGradNorm({&a, &b}, 1.0f), 5.0f);
  // Joint norm 1, direction kept.
  EXPECT_NEAR(std::hypot(a.grads()(0), b.grads()(1)), 1.0, 1e-5);
  EXPECT_NEAR(a.grads()(0) / b.grads()(1), 0.75, 1e-6);
  EXPECT_NEAR(ClipGradNorm(a, 0.1f), 0.6, 1e-5);  // a alone: 3 * (1/5)
  EXPECT_NEAR(a.grads().norm(), 0.1, 1e-6);
}

TEST(L2RegularisationTest, AddsTheGradientOfHalfLambdaThetaSquared) {
  Parameters p = TwoParams(1.0f, -2.0f);
  p.grads() << 0.5f, 0.5f;
  EXPECT_NEAR(AddL2Regularisation(p, 0.1f), 0.5 * 0.1 * 5.0, 1e-7);
  EXPECT_FLOAT_EQ(p.grads()(0), 0.6f);
  EXPECT_FLOAT_EQ(p.grads()(1), 0.3f);
}

TEST(PolyakTest, MovesTheTargetByTau) {
  QCritic online({.obs_dim = 3, .act_dim = 1, .hidden = {8}}, 1);
  QCritic target = online;
  online.parameters().values().array() += 1.0f;
  const Vector before = target.parameters().values();
  PolyakUpdate(online.parameters(), target.parameters(), 0.25f);
  const Vector expected = 0.25f * online.parameters().values() + 0.75f * before;
  EXPECT_LT((target.parameters().values() - expected).cwiseAbs().maxCoeff(), 1e-6f);
  EXPECT_NEAR((target.parameters().values() - before).mean(), 0.25, 1e-5);
  QCritic other({.obs_dim = 3, .act_dim = 1, .hidden = {9}}, 1);
  EXPECT_THROW(PolyakUpdate(other.parameters(), target.parameters(), 0.1f), Error);
}

TEST(OptimiserStateTest, RestoredAdamContinuesIdentically) {
  Parameters p = TwoParams(1.0f, -2.0f);
  Adam adam(p.layout(), {.learning_rate = 0.01f});
  for (int i = 0; i < 3; ++i) {
    p.grads() << 0.1f * i + 0.3f, -0.2f;
    adam.Step(p);
  }
  const OptimiserState saved = adam.SaveState();
  EXPECT_EQ(saved.kind, "adam");
  EXPECT_EQ(saved.step, 3);
  EXPECT_EQ(saved.values.size(), 4u);
  Parameters q = p;
  Adam restored(q.layout(), {.learning_rate = 0.01f});
  restored.LoadState(saved);
  p.grads() << 0.7f, 0.1f;
  q.grads() << 0.7f, 0.1f;
  adam.Step(p);
  restored.Step(q);
  EXPECT_EQ(Vector(p.values()), Vector(q.values()));

  Layout other;
  other.Add("y", 2, 1);
  Adam wrong(other, {});
  try {
    wrong.LoadState(saved);
    FAIL() << "loaded an optimiser state of another layout";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kLayoutMismatch);
    EXPECT_NE(std::string(e.what()).find("x 2x1"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("y 2x1"), std::string::npos) << e.what();
  }
  Sgd sgd(p.layout(), {.momentum = 0.9f});
  EXPECT_THROW(sgd.LoadState(saved), Error);  // another kind
  EXPECT_THROW(wrong.Step(p), Error);         // parameters of another layout
}

TEST(OptimiserStateTest, SgdMomentumRoundTrips) {
  Parameters p = TwoParams(1.0f, -2.0f);
  Sgd sgd(p.layout(), {.learning_rate = 0.1f, .momentum = 0.9f});
  p.grads() << 1.0f, 2.0f;
  sgd.Step(p);
  Sgd restored(p.layout(), {.learning_rate = 0.1f, .momentum = 0.9f});
  restored.LoadState(sgd.SaveState());
  Parameters q = p;
  sgd.Step(p);
  restored.Step(q);
  EXPECT_EQ(Vector(p.values()), Vector(q.values()));
  EXPECT_EQ(restored.step(), 2);
}

TEST(TrainingTest, AdamFitsAValueFunction) {
  ValueFunction v({.obs_dim = 2, .hidden = {32, 32}, .activation = Activation::kTanh}, 3);
  Adam adam(v.parameters().layout(), {.learning_rate = 3e-3f});
  std::mt19937_64 rng(4);
  const Matrix obs = testing::RandomMatrix(2, 128, rng);
  const RowVector target = (obs.row(0).array() * 2.0f).sin() + obs.row(1).array().square();
  RowVector d;
  const double initial = MseLoss(v.Forward(obs), target, d);
  double final = initial;
  for (int i = 0; i < 1500; ++i) {
    final = MseLoss(v.Forward(obs), target, d);
    v.parameters().ZeroGrad();
    v.Backward(d);
    adam.Step(v.parameters());
  }
  EXPECT_LT(final, 0.05 * initial) << "initial " << initial << " final " << final;
}

}  // namespace
}  // namespace apprentice::nets
