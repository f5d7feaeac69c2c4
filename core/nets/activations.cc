#include "core/nets/activations.h"

#include <string>

#include "core/common/error.h"

namespace apprentice::nets {

std::string_view ActivationName(Activation a) {
  switch (a) {
    case Activation::kIdentity:
      return "identity";
    case Activation::kRelu:
      return "relu";
    case Activation::kTanh:
      return "tanh";
  }
  return "?";
}

Activation ParseActivation(std::string_view name) {
  if (name == "identity") return Activation::kIdentity;
  if (name == "relu") return Activation::kRelu;
  if (name == "tanh") return Activation::kTanh;
  throw Error(ErrorCode::kConfig,
              "unknown activation '" + std::string(name) + "' (expected identity, relu or tanh)");
}

void ApplyActivation(Activation a, Matrix& z) {
  switch (a) {
    case Activation::kIdentity:
      break;
    case Activation::kRelu: {
      // Plain loops: the compiler vectorises them; Eigen's select() is not vectorised.
      float* d = z.data();
      for (Eigen::Index i = 0, n = z.size(); i < n; ++i) d[i] = d[i] > 0.0f ? d[i] : 0.0f;
      break;
    }
    case Activation::kTanh:
      z = z.array().tanh();
      break;
  }
}

void ActivationBackward(Activation a, const Matrix& y, Matrix& delta) {
  eigen_assert(y.rows() == delta.rows() && y.cols() == delta.cols());
  switch (a) {
    case Activation::kIdentity:
      break;
    case Activation::kRelu: {
      const float* a = y.data();
      float* d = delta.data();
      for (Eigen::Index i = 0, n = y.size(); i < n; ++i) d[i] = a[i] > 0.0f ? d[i] : 0.0f;
      break;
    }
    case Activation::kTanh:
      delta.array() *= 1.0f - y.array().square();
      break;
  }
}

}  // namespace apprentice::nets
