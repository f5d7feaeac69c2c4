// Running normaliser: merged statistics equal the pooled ones, state crosses processes.
#include "core/nets/normaliser.h"

#include <gtest/gtest.h>

#include "core/common/error.h"
#include "tests/nets/gradient_check.h"

namespace apprentice::nets {
namespace {

Matrix Shifted(int rows, int cols, float shift, float scale, std::mt19937_64& rng) {
  Matrix m = testing::RandomMatrix(rows, cols, rng, scale);
  m.array() += shift;
  return m;
}

TEST(NormaliserTest, MergeEqualsPooledStatistics) {
  std::mt19937_64 rng(1);
  // Three "actors" seeing different parts of the state space, in batches of uneven size.
  const Matrix a = Shifted(4, 300, 5.0f, 1.0f, rng);
  const Matrix b = Shifted(4, 17, -3.0f, 0.1f, rng);
  const Matrix c = Shifted(4, 1000, 100.0f, 10.0f, rng);
  RunningNormaliser na(4), nb(4), nc(4);
  na.Update(a.leftCols(100));
  na.Update(a.rightCols(200));
  nb.Update(b);
  for (int j = 0; j < c.cols(); j += 250) nc.Update(c.middleCols(j, 250));

  RunningNormaliser pooled(4);
  pooled.Merge(na);
  pooled.Merge(nb.state());  // as received from another process
  pooled.Merge(nc);

  Matrix all(4, a.cols() + b.cols() + c.cols());
  all << a, b, c;
  const Eigen::MatrixXd x = all.cast<double>();
  const Eigen::VectorXd mean = x.rowwise().mean();
  const Eigen::VectorXd var = (x.colwise() - mean).rowwise().squaredNorm() / x.cols();
  EXPECT_EQ(pooled.count(), all.cols());
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(pooled.mean()(i), mean(i), 1e-4 * std::abs(mean(i)) + 1e-5);
    EXPECT_NEAR(pooled.var()(i), var(i), 1e-4 * var(i));
  }
}

TEST(NormaliserTest, NormalisedOutputIsStandardAndClipped) {
  std::mt19937_64 rng(2);
  const Matrix x = Shifted(3, 5000, 7.0f, 3.0f, rng);
  RunningNormaliser n(3, 5.0f);
  Matrix out;
  n.Normalise(x.leftCols(2), out);  // no statistics yet: identity
  EXPECT_EQ(out, x.leftCols(2).cwiseMin(5.0f).cwiseMax(-5.0f));
  n.Update(x);
  n.Normalise(x, out);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(out.row(i).mean(), 0.0, 1e-3);
    EXPECT_NEAR(out.row(i).squaredNorm() / out.cols(), 1.0, 1e-2);
  }
  n.Normalise(Matrix::Constant(3, 1, 1e6f), out);
  EXPECT_EQ(out.maxCoeff(), 5.0f);
}

// min_std: a dimension that barely varied is divided by the floor, not by its own tiny spread;
// one that varied more is untouched; the floor survives SetState (statistics from the learner).
TEST(NormaliserTest, MinStdFloorsTheDivisorOfQuietDimensions) {
  Matrix seen(2, 4);
  seen << 1.0f, 1.0f, 1.0f, 1.001f,  // std ≈ 4e-4
      0.0f, 2.0f, 0.0f, 2.0f;        // std 1
  Matrix probe(2, 1);
  probe << 1.02f, 2.0f;
  RunningNormaliser plain(2), floored(2, 10.0f, 1e-8f, 0.01f);
  plain.Update(seen);
  floored.Update(seen);
  Matrix a, b;
  plain.Normalise(probe, a);
  floored.Normalise(probe, b);
  EXPECT_FLOAT_EQ(a(0, 0), 10.0f);  // 0.0198 / 4e-4 ≈ 46: clipped
  EXPECT_NEAR(b(0, 0), (1.02 - floored.mean()(0)) / 0.01, 1e-3);
  EXPECT_NEAR(b(1, 0), a(1, 0), 1e-6);
  RunningNormaliser actor(2, 10.0f, 1e-8f, 0.01f);
  actor.SetState(floored.state());
  Matrix c;
  actor.Normalise(probe, c);
  EXPECT_NEAR(c(0, 0), b(0, 0), 1e-3);
}

TEST(NormaliserTest, StateRoundTripAndDimensionChecks) {
  std::mt19937_64 rng(3);
  RunningNormaliser n(2);
  n.Update(Shifted(2, 50, 1.0f, 2.0f, rng));
  const NormaliserState s = n.state();
  ASSERT_EQ(s.mean.size(), 2u);
  EXPECT_EQ(s.count, 50);
  RunningNormaliser actor(2);
  actor.Update(Shifted(2, 10, -1.0f, 1.0f, rng));
  actor.SetState(s);  // replaced, not merged
  EXPECT_EQ(actor.count(), 50);
  EXPECT_NEAR(actor.mean()(1), n.mean()(1), 1e-6);
  EXPECT_NEAR(actor.var()(0), n.var()(0), 1e-5 * n.var()(0));
  RunningNormaliser three(3);
  EXPECT_THROW(three.Merge(n), Error);
  EXPECT_THROW(three.Merge(s), Error);
  EXPECT_THROW(three.Update(Matrix::Zero(2, 1)), Error);
}

}  // namespace
}  // namespace apprentice::nets
