// Element-wise activations of an MLP. Derivatives are computed from the activation's OUTPUT
// (ReLU: y > 0; tanh: 1 - y^2), so a layer keeps only its outputs for the backward pass.
#pragma once

#include <string_view>

#include "core/nets/tensor.h"

namespace apprentice::nets {

enum class Activation { kIdentity, kRelu, kTanh };

std::string_view ActivationName(Activation a);
// "identity", "relu", "tanh"; throws Error(kConfig) otherwise.
Activation ParseActivation(std::string_view name);

// z <- act(z), in place.
void ApplyActivation(Activation a, Matrix& z);
// delta <- delta * act'(z) where y = act(z), in place. For kIdentity nothing happens.
void ActivationBackward(Activation a, const Matrix& y, Matrix& delta);

}  // namespace apprentice::nets
