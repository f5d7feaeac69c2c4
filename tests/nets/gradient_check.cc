#include "tests/nets/gradient_check.h"

#include <fmt/format.h>

#include <cmath>

namespace apprentice::nets::testing {

Eigen::VectorXd NumericGradient(const std::function<double()>& loss, float* x, int64_t n, float h) {
  Eigen::VectorXd g(n);
  for (int64_t i = 0; i < n; ++i) {
    const float saved = x[i];
    x[i] = saved + h;
    const float up = x[i];
    const double plus = loss();
    x[i] = saved - h;
    const float down = x[i];
    const double minus = loss();
    x[i] = saved;
    g(i) = (plus - minus) / (static_cast<double>(up) - static_cast<double>(down));
  }
  return g;
}

GradientComparison CompareGradients(const Eigen::VectorXd& analytic, const Eigen::VectorXd& numeric,
                                    double abs_tol, double rel_tol) {
  GradientComparison c;
  c.relative_error = (analytic - numeric).norm() / std::max(numeric.norm(), 1e-8);
  double worst = -1;
  for (Eigen::Index i = 0; i < numeric.size(); ++i) {
    const double err = std::abs(analytic(i) - numeric(i));
    if (err > abs_tol + rel_tol * std::abs(numeric(i))) ++c.outliers;
    if (err > worst) {
      worst = err;
      c.worst = fmt::format(
          "worst element {} of {}: analytic {} numeric {} (relative norm "
          "error {}, |numeric| {})",
          i, numeric.size(), analytic(i), numeric(i), c.relative_error, numeric.norm());
    }
  }
  return c;
}

double WeightedSum(const Matrix& r, const Matrix& y) {
  return (r.cast<double>().array() * y.cast<double>().array()).sum();
}

Matrix RandomMatrix(int rows, int cols, std::mt19937_64& rng, float scale) {
  std::normal_distribution<float> normal(0.0f, scale);
  Matrix m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = normal(rng);
  return m;
}

}  // namespace apprentice::nets::testing
