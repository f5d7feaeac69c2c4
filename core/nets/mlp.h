// A dense multi-layer perceptron over column batches (features x batch, see tensor.h).
//
// An Mlp owns no parameters: it registers its tensors ("<prefix>l<i>.w", out x in, and
// "<prefix>l<i>.b", out x 1) in the Layout of the head that owns it, and every call receives that
// head's Parameters. It does own its workspace: the activations of the last Forward (needed by
// Backward and Jvp) and the backward deltas. Buffers are resized when the batch size changes and
// reused otherwise, so a training loop at a fixed batch size never allocates.
//
// Costs per call, B = batch: Forward one GEMM per layer (2*out*in*B flops); Backward one GEMM per
// layer for the weight gradient plus one per layer for the input gradient (skipped where not
// needed, see GradMode). Not thread-safe: one Mlp (and one head) per thread.
#pragma once

#include <random>
#include <string_view>
#include <vector>

#include "core/nets/activations.h"
#include "core/nets/parameters.h"

namespace apprentice::nets {

struct MlpSpec {
  int input = 0;
  std::vector<int> hidden;  // widths of the hidden layers, e.g. {256, 256}
  int output = 0;
  Activation hidden_activation = Activation::kRelu;
  Activation output_activation = Activation::kIdentity;
};

enum class GradMode {
  kParams,          // accumulate parameter gradients only
  kParamsAndInput,  // ... and compute dL/dinput
  kInputOnly,       // dL/dinput only (e.g. dQ/da for the actor update): no weight-gradient GEMMs
};

class Mlp {
 public:
  Mlp() = default;
  // Registers the layer tensors in layout. Throws Error(kInvalidArgument) on a bad spec.
  Mlp(const MlpSpec& spec, std::string_view prefix, Layout& layout);

  // PyTorch's nn.Linear default: weights and biases uniform in +-1/sqrt(fan_in); the last layer
  // is further scaled by output_scale (e.g. 3e-3 for DDPG heads so initial outputs are near 0).
  void Init(Parameters& p, std::mt19937_64& rng, float output_scale = 1.0f) const;

  // The input buffer of the next Forward(p), sized input x batch: write into it (e.g. [s; a] for a
  // critic) and call Forward(p) to avoid a copy.
  Matrix& input(int batch);
  const Matrix& Forward(const Parameters& p);
  const Matrix& Forward(const Parameters& p, const MatrixRef& x);  // copies x into input()
  const Matrix& output() const { return acts_.back(); }            // output x batch

  // dy: dL/doutput (output x batch) for the last Forward. Parameter gradients are ADDED into
  // grads, a flat vector with p's layout (normally p.grad_data()). Returns dL/dinput
  // (input x batch) for kParamsAndInput and kInputOnly, an empty matrix for kParams.
  const Matrix& Backward(const Parameters& p, const MatrixRef& dy, GradMode mode, float* grads);

  // Forward-mode derivative of the last Forward's output along a parameter direction tangent (a
  // flat vector with p's layout): returns J*tangent (output x batch). One extra pass of about the
  // cost of two forwards; used for exact Fisher-vector products (TRPO).
  const Matrix& Jvp(const Parameters& p, const float* tangent);

  int input_dim() const { return spec_.input; }
  int output_dim() const { return spec_.output; }
  int num_layers() const { return static_cast<int>(layers_.size()); }
  const MlpSpec& spec() const { return spec_; }
  // GEMM flops of one Forward / Backward at this batch size (what a benchmark counts).
  double ForwardFlops(int batch) const;
  double BackwardFlops(int batch, GradMode mode) const;

 private:
  struct Layer {
    int in = 0, out = 0;
    int weight = 0, bias = 0;  // tensor indices in the layout
    int64_t weight_offset = 0, bias_offset = 0;
    Activation activation = Activation::kIdentity;
  };
  MlpSpec spec_;
  std::vector<Layer> layers_;
  std::vector<Matrix> acts_;      // acts_[0] = input, acts_[l + 1] = output of layer l
  std::vector<Matrix> deltas_;    // deltas_[l + 1] = dL/dz of layer l
  std::vector<Matrix> tangents_;  // tangents_[l + 1] = d(acts_[l + 1]) along a parameter direction
  Matrix dinput_;
  Matrix empty_;
};

}  // namespace apprentice::nets
