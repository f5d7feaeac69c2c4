// Gradient checks and behaviour of the heads: deterministic policy, Gaussian policy (both log-std
// modes, Fisher-vector products), Q critic with grad_a Q, value function, discriminator.
#include <gtest/gtest.h>

#include <cmath>

#include "core/common/error.h"
#include "core/nets/conjugate_gradient.h"
#include "core/nets/critic.h"
#include "core/nets/deterministic_policy.h"
#include "core/nets/discriminator.h"
#include "core/nets/gaussian_policy.h"
#include "core/nets/losses.h"
#include "tests/nets/gradient_check.h"

namespace apprentice::nets {
namespace {

using testing::NumericGradient;
using testing::RandomMatrix;
using testing::WeightedSum;

Eigen::VectorXd Grads(const Parameters& p) { return p.grads().cast<double>(); }
Eigen::VectorXd Flat(const Matrix& m) {
  return Eigen::Map<const Vector>(m.data(), m.size()).cast<double>();
}

TEST(DeterministicPolicyTest, ActionsStayWithinTheBounds) {
  DeterministicPolicy pi({.obs_dim = 4,
                          .act_dim = 3,
                          .hidden = {16, 16},
                          .action_low = {-2.0f, 0.0f, -1.0f},
                          .action_high = {2.0f, 1.0f, 3.0f}},
                         1);
  std::mt19937_64 rng(2);
  const Matrix a = pi.Forward(RandomMatrix(4, 500, rng, 100.0f));
  for (int i = 0; i < 3; ++i) {
    EXPECT_GE(a.row(i).minCoeff(), pi.action_low()(i));
    EXPECT_LE(a.row(i).maxCoeff(), pi.action_high()(i));
  }
  // Saturated inputs reach both ends of the range, so the squashing really maps onto [low, high].
  EXPECT_LT(a.row(1).minCoeff(), 0.05f);
  EXPECT_GT(a.row(1).maxCoeff(), 0.95f);
}

TEST(DeterministicPolicyTest, RejectsBadBounds) {
  EXPECT_THROW(DeterministicPolicy({.obs_dim = 2, .act_dim = 2, .action_low = {0.0f}}, 1), Error);
  EXPECT_THROW(DeterministicPolicy(
                   {.obs_dim = 2, .act_dim = 1, .action_low = {1.0f}, .action_high = {1.0f}}, 1),
               Error);
}

TEST(DeterministicPolicyTest, GradientsMatchFiniteDifferences) {
  DeterministicPolicy pi({.obs_dim = 4,
                          .act_dim = 2,
                          .hidden = {8, 8},
                          .action_low = {-3.0f, 0.0f},
                          .action_high = {1.0f, 0.5f}},
                         3);
  std::mt19937_64 rng(4);
  const Matrix obs = RandomMatrix(4, 5, rng);
  const Matrix r = RandomMatrix(2, 5, rng);
  pi.Forward(obs);
  pi.parameters().ZeroGrad();
  pi.Backward(r);
  const Eigen::VectorXd numeric =
      NumericGradient([&] { return WeightedSum(r, pi.Forward(obs)); }, pi.parameters().value_data(),
                      pi.parameters().size(), 1e-3f);
  EXPECT_GRADIENTS_NEAR(Grads(pi.parameters()), numeric, 2e-3, 1e-2, 2);
}

GaussianPolicy MakeGaussian(LogStdMode mode, uint64_t seed) {
  return GaussianPolicy({.obs_dim = 4,
                         .act_dim = 2,
                         .hidden = {8, 8},
                         .log_std_mode = mode,
                         .initial_log_std = -0.3f,
                         .output_init_scale = 1.0f},
                        seed);
}

TEST(GaussianPolicyTest, LogProbAndEntropyMatchTheDensity) {
  for (LogStdMode mode : {LogStdMode::kStateIndependent, LogStdMode::kStateDependent}) {
    GaussianPolicy pi = MakeGaussian(mode, 5);
    std::mt19937_64 rng(6);
    pi.Forward(RandomMatrix(4, 3, rng));
    const Matrix a = RandomMatrix(2, 3, rng);
    RowVector logp, entropy;
    pi.LogProb(a, logp);
    pi.Entropy(entropy);
    for (int b = 0; b < 3; ++b) {
      double lp = 0, h = 0;
      for (int i = 0; i < 2; ++i) {
        const double s = std::exp(double{pi.log_std()(i, b)});
        const double z = (a(i, b) - pi.mean()(i, b)) / s;
        lp += -0.5 * z * z - std::log(s) - 0.5 * std::log(2 * M_PI);
        h += 0.5 * std::log(2 * M_PI * M_E * s * s);
      }
      EXPECT_NEAR(logp(b), lp, 1e-4);
      EXPECT_NEAR(entropy(b), h, 1e-5);
    }
  }
}

TEST(GaussianPolicyTest, SamplesFollowMeanAndStd) {
  GaussianPolicy pi = MakeGaussian(LogStdMode::kStateIndependent, 7);
  pi.Forward(Matrix::Ones(4, 1).replicate(1, 20000));
  Matrix a;
  std::mt19937_64 rng(8);
  pi.Sample(rng, a);
  for (int i = 0; i < 2; ++i) {
    const double mean = a.row(i).cast<double>().mean();
    const double std = std::sqrt((a.row(i).cast<double>().array() - mean).square().mean());
    EXPECT_NEAR(mean, pi.mean()(i, 0), 0.02);
    EXPECT_NEAR(std, std::exp(pi.log_std()(i, 0)), 0.02);
  }
}

TEST(GaussianPolicyTest, LogProbAndEntropyGradientsMatchFiniteDifferences) {
  for (LogStdMode mode : {LogStdMode::kStateIndependent, LogStdMode::kStateDependent}) {
    SCOPED_TRACE(mode == LogStdMode::kStateIndependent ? "state-independent" : "dependent");
    GaussianPolicy pi = MakeGaussian(mode, 9);
    std::mt19937_64 rng(10);
    const Matrix obs = RandomMatrix(4, 6, rng);
    const Matrix a = RandomMatrix(2, 6, rng);
    const RowVector c = RandomMatrix(1, 6, rng);
    const RowVector e = RandomMatrix(1, 6, rng);
    auto loss = [&] {
      RowVector logp, h;
      pi.Forward(obs);
      pi.LogProb(a, logp);
      pi.Entropy(h);
      return WeightedSum(c, logp) + WeightedSum(e, h);
    };
    loss();
    pi.parameters().ZeroGrad();
    pi.Backward(a, c, e);
    const Eigen::VectorXd numeric =
        NumericGradient(loss, pi.parameters().value_data(), pi.parameters().size(), 1e-2f);
    EXPECT_GRADIENTS_NEAR(Grads(pi.parameters()), numeric, 2e-3, 1e-2, 0);
  }
}

TEST(GaussianPolicyTest, FisherVectorProductIsTheKlHessian) {
  for (LogStdMode mode : {LogStdMode::kStateIndependent, LogStdMode::kStateDependent}) {
    SCOPED_TRACE(mode == LogStdMode::kStateIndependent ? "state-independent" : "dependent");
    GaussianPolicy pi = MakeGaussian(mode, 11);
    std::mt19937_64 rng(12);
    const Matrix obs = RandomMatrix(4, 8, rng);
    const Vector theta = pi.parameters().values();
    pi.Forward(obs);
    const Matrix mean_old = pi.mean(), log_std_old = pi.log_std();
    // Gradient of mean KL(old || theta); zero at theta_old, its derivative along v is F v.
    auto kl_grad = [&](const Vector& at) {
      pi.parameters().values() = at;
      pi.Forward(obs);
      RowVector kl;
      Matrix dm, dls;
      DiagGaussianKl(mean_old, log_std_old, pi.mean(), pi.log_std(), kl, &dm, &dls, 1.0f / 8);
      pi.parameters().ZeroGrad();
      pi.BackwardMeanLogStd(dm, dls);
      return Vector(pi.parameters().grads());
    };
    const Vector v = RandomMatrix(static_cast<int>(theta.size()), 1, rng);
    const float h = 1e-3f;
    const Vector numeric = (kl_grad(theta + h * v) - kl_grad(theta - h * v)) / (2 * h);

    pi.parameters().values() = theta;
    pi.Forward(obs);
    pi.parameters().grads().setConstant(7.0f);
    Vector fv, fv_damped;
    pi.FisherVectorProduct(v, 0.0f, fv);
    pi.FisherVectorProduct(v, 0.1f, fv_damped);
    EXPECT_LT((fv - numeric).norm() / numeric.norm(), 1e-2);
    EXPECT_LT((fv_damped - fv - 0.1f * v).norm(), 1e-4f * v.norm());
    EXPECT_EQ(pi.parameters().grads().minCoeff(), 7.0f);  // gradients untouched
    EXPECT_EQ(pi.parameters().grads().maxCoeff(), 7.0f);
    EXPECT_GT(v.dot(fv), 0.0f);  // positive semi-definite
  }
}

TEST(GaussianPolicyTest, HalfTheFisherQuadraticIsTheKlOfASmallStep) {
  for (LogStdMode mode : {LogStdMode::kStateIndependent, LogStdMode::kStateDependent}) {
    GaussianPolicy pi = MakeGaussian(mode, 22);
    std::mt19937_64 rng(23);
    const Matrix obs = RandomMatrix(4, 32, rng);
    pi.Forward(obs);
    const Matrix mean_old = pi.mean(), log_std_old = pi.log_std();
    const Vector v = 1e-2f * Vector(RandomMatrix(static_cast<int>(pi.parameters().size()), 1, rng));
    Vector fv;
    pi.FisherVectorProduct(v, 0.0f, fv);
    pi.parameters().values() += v;
    pi.Forward(obs);
    RowVector kl;
    DiagGaussianKl(mean_old, log_std_old, pi.mean(), pi.log_std(), kl);
    EXPECT_NEAR(kl.mean(), 0.5f * v.dot(fv), 0.05 * 0.5 * v.dot(fv));
  }
}

TEST(ConjugateGradientTest, SolvesASymmetricPositiveDefiniteSystem) {
  std::mt19937_64 rng(13);
  const Matrix m = RandomMatrix(20, 20, rng);
  const Matrix a = m * m.transpose() + Matrix::Identity(20, 20);
  const Vector b = RandomMatrix(20, 1, rng);
  const Vector x = ConjugateGradient([&](const Vector& p, Vector& out) { out = a * p; }, b, 60);
  EXPECT_LT((a * x - b).norm() / b.norm(), 1e-3f);
}

TEST(GaussianPolicyTest, NaturalGradientStepHasThePlannedKl) {
  // One TRPO step as the reimplementations take it (cg_iters 10, cg_damping 0.1, max_kl 0.01):
  // x = (F + 0.1 I)^-1 g by CG, scaled so that 0.5 s^T (F + 0.1 I) s = max_kl. The damped
  // quadratic over-estimates the KL, so the measured KL(old || new) is at most about max_kl,
  // and the surrogate improves.
  GaussianPolicy pi = MakeGaussian(LogStdMode::kStateIndependent, 20);
  std::mt19937_64 rng(21);
  const int batch = 64;
  const Matrix obs = RandomMatrix(4, batch, rng);
  pi.Forward(obs);
  Matrix actions;
  pi.Sample(rng, actions);
  const RowVector adv = RandomMatrix(1, batch, rng);
  RowVector old_logp;
  pi.LogProb(actions, old_logp);
  const Matrix mean_old = pi.mean(), log_std_old = pi.log_std();
  // Surrogate mean(A * logp): its gradient is the policy gradient.
  pi.parameters().ZeroGrad();
  pi.Backward(actions, adv / static_cast<float>(batch), RowVector::Zero(batch));
  const Vector g = pi.parameters().grads();
  const Vector x = ConjugateGradient(
      [&](const Vector& v, Vector& out) { pi.FisherVectorProduct(v, 0.1f, out); }, g, 10);
  Vector fx;
  pi.FisherVectorProduct(x, 0.1f, fx);
  const float delta = 0.01f;
  const Vector step = std::sqrt(2 * delta / x.dot(fx)) * x;
  const Vector theta = pi.parameters().values();
  pi.parameters().values() = theta + step;
  pi.Forward(obs);
  RowVector kl, logp;
  DiagGaussianKl(mean_old, log_std_old, pi.mean(), pi.log_std(), kl);
  EXPECT_LT(kl.mean(), 1.2f * delta);
  EXPECT_GT(kl.mean(), 0.2f * delta);
  pi.LogProb(actions, logp);
  EXPECT_GT((logp - old_logp).dot(adv), 0.0f);
}

TEST(QCriticTest, ParameterAndActionGradientsMatchFiniteDifferences) {
  QCritic q({.obs_dim = 4, .act_dim = 2, .hidden = {8, 8}}, 14);
  std::mt19937_64 rng(15);
  const Matrix obs = RandomMatrix(4, 5, rng);
  Matrix act = RandomMatrix(2, 5, rng);
  const RowVector r = RandomMatrix(1, 5, rng);
  auto loss = [&] { return WeightedSum(r, q.Forward(obs, act)); };
  loss();
  q.parameters().ZeroGrad();
  const Matrix da = q.Backward(r, GradMode::kParamsAndInput);
  ASSERT_EQ(da.rows(), 2);
  ASSERT_EQ(da.cols(), 5);
  const Eigen::VectorXd numeric =
      NumericGradient(loss, q.parameters().value_data(), q.parameters().size(), 1e-3f);
  EXPECT_GRADIENTS_NEAR(Grads(q.parameters()), numeric, 2e-3, 1e-2, 2);
  const Eigen::VectorXd numeric_a = NumericGradient(loss, act.data(), act.size(), 1e-3f);
  EXPECT_GRADIENTS_NEAR(Flat(da), numeric_a, 2e-3, 1e-2, 1);

  // grad_a Q alone (the actor update, DDPGfD priorities): same values, parameters untouched.
  const Vector grads = q.parameters().grads();
  q.Forward(obs, act);
  const Matrix only = q.Backward(r, GradMode::kInputOnly);
  EXPECT_LT((only - da).cwiseAbs().maxCoeff(), 1e-6f);
  EXPECT_EQ(Vector(q.parameters().grads()), grads);
  EXPECT_EQ(q.action_gradient(), only);
}

TEST(QCriticTest, TwinCriticsAreIndependent) {
  const CriticSpec spec{.obs_dim = 3, .act_dim = 1, .hidden = {16, 16}};
  QCritic q1(spec, 1), q2(spec, 2);
  EXPECT_EQ(q1.parameters().layout(), q2.parameters().layout());
  std::mt19937_64 rng(3);
  const Matrix obs = RandomMatrix(3, 4, rng), act = RandomMatrix(1, 4, rng);
  const Matrix a = q1.Forward(obs, act), b = q2.Forward(obs, act);
  EXPECT_GT((a - b).cwiseAbs().maxCoeff(), 1e-3f);
  q1.parameters().values().setZero();
  EXPECT_EQ(q2.Forward(obs, act), b);
}

TEST(ValueFunctionTest, ValueLossGradientMatchesFiniteDifferences) {
  ValueFunction v({.obs_dim = 4, .hidden = {8, 8}, .activation = Activation::kTanh}, 16);
  std::mt19937_64 rng(17);
  const Matrix obs = RandomMatrix(4, 6, rng);
  const RowVector returns = RandomMatrix(1, 6, rng);
  RowVector d;
  auto loss = [&] { return MseLoss(v.Forward(obs), returns, d, 0.5f); };
  loss();
  v.parameters().ZeroGrad();
  v.Backward(d);
  const Eigen::VectorXd numeric =
      NumericGradient(loss, v.parameters().value_data(), v.parameters().size(), 1e-2f);
  EXPECT_GRADIENTS_NEAR(Grads(v.parameters()), numeric, 2e-3, 1e-2, 0);
}

TEST(DiscriminatorTest, LogitLossGradientMatchesFiniteDifferences) {
  Discriminator disc({.obs_dim = 4, .act_dim = 2, .hidden = {8, 8}}, 18);
  std::mt19937_64 rng(19);
  // Expert and agent samples share one forward pass: expert columns first.
  const Matrix obs = RandomMatrix(4, 7, rng), act = RandomMatrix(2, 7, rng);
  RowVector d_expert, d_agent;
  auto loss = [&] {
    const ConstRowVectorMap logits = disc.Forward(obs, act);
    return DiscriminatorLoss(logits.leftCols(3), logits.rightCols(4), d_expert, d_agent);
  };
  loss();
  RowVector d(7);
  d << d_expert, d_agent;
  disc.parameters().ZeroGrad();
  disc.Backward(d);
  const Eigen::VectorXd numeric =
      NumericGradient(loss, disc.parameters().value_data(), disc.parameters().size(), 1e-2f);
  EXPECT_GRADIENTS_NEAR(Grads(disc.parameters()), numeric, 2e-3, 1e-2, 0);
}

}  // namespace
}  // namespace apprentice::nets
