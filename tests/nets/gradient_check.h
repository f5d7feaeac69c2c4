// Central finite differences for the nets tests. The networks are float32, so the loss is summed
// in double and the step h is chosen per test (1e-2 for smooth nets, 1e-3 across ReLU kinks);
// comparisons combine a relative norm bound with an element-wise bound.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <random>
#include <string>

#include "core/nets/tensor.h"

namespace apprentice::nets::testing {

// d loss / d x_i for every i, perturbing x in place (restored afterwards).
Eigen::VectorXd NumericGradient(const std::function<double()>& loss, float* x, int64_t n, float h);

struct GradientComparison {
  double relative_error = 0;  // |analytic - numeric| / max(|numeric|, 1e-8)
  int64_t outliers = 0;       // elements off by more than abs_tol + rel_tol * |numeric|
  std::string worst;          // description of the worst element, for failure messages
};
GradientComparison CompareGradients(const Eigen::VectorXd& analytic, const Eigen::VectorXd& numeric,
                                    double abs_tol, double rel_tol);

// sum(R .* Y) in double: a scalar loss with a dense, known dL/dY = R.
double WeightedSum(const Matrix& r, const Matrix& y);

Matrix RandomMatrix(int rows, int cols, std::mt19937_64& rng, float scale = 1.0f);

}  // namespace apprentice::nets::testing

// Expects analytic ~ numeric: relative norm error below rel and at most max_outliers elements
// outside abs + 10 * rel * |numeric|.
#define EXPECT_GRADIENTS_NEAR(analytic, numeric, abs, rel, max_outliers)                   \
  do {                                                                                     \
    const auto cmp_ =                                                                      \
        ::apprentice::nets::testing::CompareGradients(analytic, numeric, abs, 10 * (rel)); \
    EXPECT_LT(cmp_.relative_error, rel) << cmp_.worst;                                     \
    EXPECT_LE(cmp_.outliers, max_outliers) << cmp_.worst;                                  \
  } while (0)
