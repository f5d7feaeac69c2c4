// Losses: gradients against finite differences, logit-space losses finite for huge logits.
#include "core/nets/losses.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/nets/gradient_check.h"

namespace apprentice::nets {
namespace {

using testing::NumericGradient;
using testing::RandomMatrix;

Eigen::VectorXd Flat(const Matrix& m) {
  return Eigen::Map<const Vector>(m.data(), m.size()).cast<double>();
}

TEST(LossesTest, SoftplusAndLogSigmoidAreStable) {
  EXPECT_FLOAT_EQ(Softplus(0.0f), std::log(2.0f));
  EXPECT_FLOAT_EQ(Softplus(1e30f), 1e30f);
  EXPECT_EQ(Softplus(-1e30f), 0.0f);
  EXPECT_NEAR(Softplus(-20.0f), std::exp(-20.0), 1e-12);
  RowVector x(5), out;
  x << -1e30f, -100.0f, 0.0f, 100.0f, 1e30f;
  LogSigmoid(x, out);
  EXPECT_FLOAT_EQ(out(0), -1e30f);
  EXPECT_FLOAT_EQ(out(1), -100.0f);
  EXPECT_FLOAT_EQ(out(2), -std::log(2.0f));
  EXPECT_EQ(out(4), 0.0f);
  EXPECT_TRUE(out.allFinite());
  EXPECT_EQ(Sigmoid(-1e30f), 0.0f);
  EXPECT_EQ(Sigmoid(1e30f), 1.0f);
}

TEST(LossesTest, DiscriminatorLossIsFiniteForHugeLogits) {
  RowVector expert(3), agent(3), de, da;
  expert << 1e30f, -1e30f, 1e4f;
  agent << -1e30f, 1e30f, -1e4f;
  const double loss = DiscriminatorLoss(expert, agent, de, da);
  EXPECT_TRUE(std::isfinite(loss));
  EXPECT_NEAR(loss, 1e30 / 3 + 1e30 / 3, 1e24);  // the two confidently wrong samples
  EXPECT_TRUE(de.allFinite());
  EXPECT_TRUE(da.allFinite());
  EXPECT_FLOAT_EQ(de(1), -1.0f / 3);  // wrong and saturated: full gradient, no NaN
  EXPECT_FLOAT_EQ(da(1), 1.0f / 3);
  EXPECT_EQ(de(0), 0.0f);
  // Perfectly separated: loss 0, not NaN.
  expert << 1e30f, 1e30f, 1e30f;
  agent << -1e30f, -1e30f, -1e30f;
  EXPECT_EQ(DiscriminatorLoss(expert, agent, de, da), 0.0);
}

TEST(LossesTest, DiscriminatorLossGradientMatchesFiniteDifferences) {
  std::mt19937_64 rng(1);
  RowVector expert = RandomMatrix(1, 5, rng, 3.0f), agent = RandomMatrix(1, 4, rng, 3.0f);
  RowVector de, da, sink_e, sink_a;
  DiscriminatorLoss(expert, agent, de, da);
  auto loss = [&] { return DiscriminatorLoss(expert, agent, sink_e, sink_a); };
  EXPECT_GRADIENTS_NEAR(Flat(de), NumericGradient(loss, expert.data(), 5, 1e-2f), 1e-4, 1e-3, 0);
  EXPECT_GRADIENTS_NEAR(Flat(da), NumericGradient(loss, agent.data(), 4, 1e-2f), 1e-4, 1e-3, 0);
  // Equivalent to binary cross-entropy on probabilities where those are representable.
  double bce = 0;
  for (int i = 0; i < 5; ++i) bce -= std::log(1 / (1 + std::exp(-double{expert(i)}))) / 5;
  for (int i = 0; i < 4; ++i) bce -= std::log(1 - 1 / (1 + std::exp(-double{agent(i)}))) / 4;
  EXPECT_NEAR(loss(), bce, 1e-5);
}

TEST(LossesTest, MseGradientsMatchFiniteDifferences) {
  std::mt19937_64 rng(2);
  RowVector pred = RandomMatrix(1, 6, rng), target = RandomMatrix(1, 6, rng);
  RowVector w = RandomMatrix(1, 6, rng).cwiseAbs(), d, sink;
  WeightedMseLoss(pred, target, w, d, 0.5f);
  EXPECT_GRADIENTS_NEAR(
      Flat(d),
      NumericGradient([&] { return WeightedMseLoss(pred, target, w, sink, 0.5f); }, pred.data(), 6,
                      1e-2f),
      1e-4, 1e-3, 0);
  EXPECT_NEAR(MseLoss(pred, target, d), (pred - target).cast<double>().squaredNorm() / 6, 1e-6);
  EXPECT_NEAR(WeightedMseLoss(pred, target, RowVector::Ones(6), sink), MseLoss(pred, target, d),
              1e-6);
}

TEST(LossesTest, PpoClipLossGradientAndStatistics) {
  std::mt19937_64 rng(3);
  const int n = 40;
  RowVector old_logp = RandomMatrix(1, n, rng), adv = RandomMatrix(1, n, rng);
  // Ratios spread over [0.5, 1.5] so both clipped and unclipped samples occur.
  RowVector logp = old_logp + RowVector::LinSpaced(n, std::log(0.5f), std::log(1.5f));
  RowVector d, sink;
  const PpoLossStats stats = PpoClipLoss(logp, old_logp, adv, 0.2f, d);
  auto loss = [&] { return PpoClipLoss(logp, old_logp, adv, 0.2f, sink).loss; };
  EXPECT_GRADIENTS_NEAR(Flat(d), NumericGradient(loss, logp.data(), n, 1e-3f), 1e-4, 1e-3, 0);
  EXPECT_GT(stats.clip_fraction, 0.3);
  EXPECT_LT(stats.clip_fraction, 0.9);
  EXPECT_GT(stats.approx_kl, 0.0);
  // Where the ratio is clipped and clipping binds, no gradient flows.
  int zero = 0;
  for (int i = 0; i < n; ++i) zero += d(i) == 0.0f;
  EXPECT_GT(zero, 0);
  // At ratio 1 the loss is -mean(A).
  EXPECT_NEAR(PpoClipLoss(old_logp, old_logp, adv, 0.2f, sink).loss, -adv.mean(), 1e-6);
}

TEST(LossesTest, DiagGaussianKlValueAndGradient) {
  std::mt19937_64 rng(4);
  const Matrix m0 = RandomMatrix(3, 4, rng), s0 = RandomMatrix(3, 4, rng, 0.5f);
  Matrix m1 = RandomMatrix(3, 4, rng), s1 = RandomMatrix(3, 4, rng, 0.5f);
  RowVector kl;
  DiagGaussianKl(m0, s0, m0, s0, kl);
  EXPECT_LT(kl.cwiseAbs().maxCoeff(), 1e-6f);
  // One dimension by hand: N(0, 1) || N(1, e^2) = 1 + (1 + 1)/(2 e^2) - 1/2.
  Matrix a = Matrix::Zero(1, 1), b = Matrix::Ones(1, 1);
  DiagGaussianKl(a, a, b, b, kl);
  EXPECT_NEAR(kl(0), 0.5 + 1.0 / std::exp(2.0), 1e-6);

  Matrix dm, ds;
  DiagGaussianKl(m0, s0, m1, s1, kl, &dm, &ds, 0.25f);
  EXPECT_GT(kl.minCoeff(), 0.0f);
  auto loss = [&] {
    RowVector k;
    DiagGaussianKl(m0, s0, m1, s1, k);
    return 0.25 * k.cast<double>().sum();
  };
  EXPECT_GRADIENTS_NEAR(Flat(dm), NumericGradient(loss, m1.data(), m1.size(), 1e-2f), 1e-4, 1e-3,
                        0);
  EXPECT_GRADIENTS_NEAR(Flat(ds), NumericGradient(loss, s1.data(), s1.size(), 1e-2f), 1e-4, 2e-3,
                        0);
}

}  // namespace
}  // namespace apprentice::nets
