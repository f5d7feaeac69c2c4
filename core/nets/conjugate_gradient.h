// Conjugate gradient for TRPO's natural-gradient step: solves A x = b for a symmetric positive
// definite A given only as a product (GaussianPolicy::FisherVectorProduct). Costs `iterations`
// products plus O(n) vector work each; stops early once the squared residual is below tolerance.
#pragma once

#include <functional>

#include "core/nets/tensor.h"

namespace apprentice::nets {

// apply(x, out) must set out = A x.
using LinearOperator = std::function<void(const Vector& x, Vector& out)>;

Vector ConjugateGradient(const LinearOperator& apply, const Vector& b, int iterations,
                         double residual_tolerance = 1e-10);

}  // namespace apprentice::nets
