#include "core/nets/activations.h"

#include <string>

#include "core/common/error.h"

namespace apprentice::nets {

std::string_view ActivationName(Activation a) {
  switch (a) {
    case Activation::kIdentity: return "identity";
    case Activation::kRelu: return "relu";
    case Activation::kTanh: return "tanh";
  }
  return "?";
}

Activation ParseActivation(std::string_view name) {
  if (name == "identity") return Activation::kIdentity;
  if (name == "relu") return Activation::kRelu;
  if (name == "tanh") return Activation::kTanh;
  throw Error(ErrorCode::kConfig, "unknown activation '" + std::string(name) +
                                      "' (expected identity, relu or tanh)");
}

void ApplyActivation(Activation a, Matrix& z) {
  switch (a) {
    case Activation::kIdentity: break;
    case Activation::kRelu: z = z.cwiseMax(0.0f); break;
    case Activation::kTanh: z = z.array().tanh(); break;
  }
}

void ActivationBackward(Activation a, const Matrix& y, Matrix& delta) {
  switch (a) {
    case Activation::kIdentity: break;
    case Activation::kRelu: delta = (y.array() > 0.0f).select(delta, 0.0f); break;
    case Activation::kTanh: delta.array() *= 1.0f - y.array().square(); break;
  }
}

}  // namespace apprentice::nets
