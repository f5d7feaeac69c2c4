#include "core/nets/conjugate_gradient.h"

namespace apprentice::nets {

Vector ConjugateGradient(const LinearOperator& apply, const Vector& b, int iterations,
                         double residual_tolerance) {
  Vector x = Vector::Zero(b.size());
  Vector r = b;
  Vector p = b;
  Vector ap(b.size());
  double rr = r.cast<double>().squaredNorm();
  for (int i = 0; i < iterations && rr > residual_tolerance; ++i) {
    apply(p, ap);
    const double pap = p.cast<double>().dot(ap.cast<double>());
    if (pap <= 0) break;  // not positive definite along p: stop with the current iterate
    const auto alpha = static_cast<float>(rr / pap);
    x += alpha * p;
    r -= alpha * ap;
    const double rr_new = r.cast<double>().squaredNorm();
    p = r + static_cast<float>(rr_new / rr) * p;
    rr = rr_new;
  }
  return x;
}

}  // namespace apprentice::nets
