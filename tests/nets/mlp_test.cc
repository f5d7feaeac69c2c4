#include "core/nets/mlp.h"

#include <gtest/gtest.h>

#include "core/common/error.h"
#include "tests/nets/gradient_check.h"

namespace apprentice::nets {
namespace {

using testing::NumericGradient;
using testing::RandomMatrix;
using testing::WeightedSum;

struct Net {
  Layout layout;
  Mlp mlp;
  Parameters params;
};

Net MakeNet(Activation hidden, Activation out, uint64_t seed, int input = 5, int output = 3) {
  Net n;
  n.mlp = Mlp(MlpSpec{input, {7, 6}, output, hidden, out}, "m.", n.layout);
  n.params = Parameters(n.layout);
  std::mt19937_64 rng(seed);
  n.mlp.Init(n.params, rng);
  return n;
}

TEST(MlpTest, LayoutNamesEveryTensor) {
  Net n = MakeNet(Activation::kRelu, Activation::kIdentity, 1);
  EXPECT_EQ(n.layout.ToString(),
            "m.l0.w 7x5\nm.l0.b 7x1\nm.l1.w 6x7\nm.l1.b 6x1\nm.l2.w 3x6\nm.l2.b 3x1\n");
  EXPECT_EQ(n.params.size(), 7 * 5 + 7 + 6 * 7 + 6 + 3 * 6 + 3);
}

TEST(MlpTest, ForwardMatchesTheLayerFormula) {
  Net n = MakeNet(Activation::kRelu, Activation::kTanh, 2);
  std::mt19937_64 rng(3);
  const Matrix x = RandomMatrix(5, 4, rng);
  const Matrix y = n.mlp.Forward(n.params, x);
  const Matrix& w0 = n.params.tensor(0);
  const Matrix h0 = ((w0 * x).colwise() + Vector(n.params.tensor(1))).cwiseMax(0.0f);
  const Matrix h1 =
      ((Matrix(n.params.tensor(2)) * h0).colwise() + Vector(n.params.tensor(3))).cwiseMax(0.0f);
  const Matrix expected =
      ((Matrix(n.params.tensor(4)) * h1).colwise() + Vector(n.params.tensor(5))).array().tanh();
  ASSERT_EQ(y.rows(), 3);
  ASSERT_EQ(y.cols(), 4);
  EXPECT_LT((y - expected).cwiseAbs().maxCoeff(), 1e-5f);
  // A different batch size resizes the workspace and still agrees column by column.
  const Matrix y1 = n.mlp.Forward(n.params, x.leftCols(1));
  EXPECT_LT((y1 - expected.leftCols(1)).cwiseAbs().maxCoeff(), 1e-5f);
}

void CheckMlpGradients(Activation hidden, Activation out, float h, int max_outliers) {
  Net n = MakeNet(hidden, out, 4);
  std::mt19937_64 rng(5);
  Matrix x = RandomMatrix(5, 4, rng);
  const Matrix r = RandomMatrix(3, 4, rng);
  auto loss = [&] { return WeightedSum(r, n.mlp.Forward(n.params, x)); };

  n.mlp.Forward(n.params, x);
  n.params.ZeroGrad();
  const Matrix dx = n.mlp.Backward(n.params, r, GradMode::kParamsAndInput, n.params.grad_data());
  const Eigen::VectorXd analytic = n.params.grads().cast<double>();
  const Eigen::VectorXd numeric = NumericGradient(loss, n.params.value_data(), n.params.size(), h);
  EXPECT_GRADIENTS_NEAR(analytic, numeric, 2e-3, 1e-2, max_outliers);

  const Eigen::VectorXd numeric_x = NumericGradient(loss, x.data(), x.size(), h);
  const Eigen::VectorXd analytic_x = Eigen::Map<const Vector>(dx.data(), dx.size()).cast<double>();
  EXPECT_GRADIENTS_NEAR(analytic_x, numeric_x, 2e-3, 1e-2, max_outliers);
}

TEST(MlpTest, ReluGradientsMatchFiniteDifferences) {
  CheckMlpGradients(Activation::kRelu, Activation::kIdentity, 1e-3f, 2);
}

TEST(MlpTest, TanhGradientsMatchFiniteDifferences) {
  CheckMlpGradients(Activation::kTanh, Activation::kTanh, 1e-2f, 0);
}

TEST(MlpTest, InputOnlyLeavesParameterGradientsAlone) {
  Net n = MakeNet(Activation::kRelu, Activation::kIdentity, 6);
  std::mt19937_64 rng(7);
  const Matrix x = RandomMatrix(5, 8, rng);
  const Matrix r = RandomMatrix(3, 8, rng);
  n.mlp.Forward(n.params, x);
  n.params.ZeroGrad();
  const Matrix full = n.mlp.Backward(n.params, r, GradMode::kParamsAndInput, n.params.grad_data());
  const Vector grads = n.params.grads();
  const Matrix only = n.mlp.Backward(n.params, r, GradMode::kInputOnly, n.params.grad_data());
  EXPECT_EQ(full, only);
  EXPECT_EQ(Vector(n.params.grads()), grads);
  // kParams accumulates: a second pass doubles the gradient and returns no input gradient.
  EXPECT_EQ(n.mlp.Backward(n.params, r, GradMode::kParams, n.params.grad_data()).size(), 0);
  EXPECT_LT((Vector(n.params.grads()) - 2 * grads).cwiseAbs().maxCoeff(), 1e-5f);
}

TEST(MlpTest, JvpMatchesDirectionalFiniteDifference) {
  Net n = MakeNet(Activation::kTanh, Activation::kIdentity, 8);
  std::mt19937_64 rng(9);
  const Matrix x = RandomMatrix(5, 4, rng);
  const Vector v = RandomMatrix(static_cast<int>(n.params.size()), 1, rng);
  n.mlp.Forward(n.params, x);
  const Matrix jv = n.mlp.Jvp(n.params, v.data());
  const Vector theta = n.params.values();
  const float h = 3e-3f;  // v has norm ~10: the step is ~3e-2 long
  n.params.values() = theta + h * v;
  const Matrix plus = n.mlp.Forward(n.params, x);
  n.params.values() = theta - h * v;
  const Matrix minus = n.mlp.Forward(n.params, x);
  const Matrix numeric = (plus - minus) / (2 * h);
  EXPECT_LT((jv - numeric).norm() / numeric.norm(), 3e-3);
}

TEST(MlpTest, FlopCountsFollowTheGemmShapes) {
  Net n = MakeNet(Activation::kRelu, Activation::kIdentity, 1);
  const double per_sample = 2.0 * (7 * 5 + 6 * 7 + 3 * 6);
  EXPECT_DOUBLE_EQ(n.mlp.ForwardFlops(10), 10 * per_sample);
  EXPECT_DOUBLE_EQ(n.mlp.BackwardFlops(10, GradMode::kParamsAndInput), 20 * per_sample);
  EXPECT_DOUBLE_EQ(n.mlp.BackwardFlops(10, GradMode::kParams), 10 * (2 * per_sample - 70));
  EXPECT_DOUBLE_EQ(n.mlp.BackwardFlops(10, GradMode::kInputOnly), 10 * per_sample);
}

TEST(MlpTest, RejectsWrongShapes) {
  Net n = MakeNet(Activation::kRelu, Activation::kIdentity, 1);
  EXPECT_THROW(n.mlp.Forward(n.params, Matrix::Zero(4, 2)), Error);
  n.mlp.Forward(n.params, Matrix::Zero(5, 2));
  EXPECT_THROW(
      n.mlp.Backward(n.params, Matrix::Zero(3, 3), GradMode::kParams, n.params.grad_data()), Error);
}

}  // namespace
}  // namespace apprentice::nets
