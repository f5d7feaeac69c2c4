// First-order optimisers over a Parameters' flat gradient, plus the gradient utilities the
// learners share: norm clipping, L2 regularisation and Polyak-averaged targets.
//
// An optimiser is bound to one layout (it checks the hash at every Step) and keeps its state in
// flat vectors of the same length; SaveState/LoadState round-trip it for learner checkpoints.
// Step costs O(parameters) and does not clear gradients (call Parameters::ZeroGrad).
#pragma once

#include <cstdint>
#include <initializer_list>
#include <string>
#include <vector>

#include "core/nets/parameters.h"

namespace apprentice::nets {

struct OptimiserState {
  std::string kind;    // "adam" or "sgd"
  std::string layout;  // layout text of the parameters it optimises
  uint64_t layout_hash = 0;
  int64_t step = 0;
  std::vector<float> values;  // adam: m then v; sgd: velocity (empty without momentum)
};

// PyTorch's Adam (coupled L2: g += weight_decay * theta):
//   m = b1 m + (1-b1) g;  v = b2 v + (1-b2) g^2;
//   theta -= lr * (m / (1-b1^t)) / (sqrt(v / (1-b2^t)) + eps)
struct AdamConfig {
  float learning_rate = 1e-3f;
  float beta1 = 0.9f;
  float beta2 = 0.999f;
  float epsilon = 1e-8f;
  float weight_decay = 0.0f;
};

class Adam {
 public:
  Adam(const Layout& layout, const AdamConfig& config);
  // Throws Error(kLayoutMismatch) when p has another layout.
  void Step(Parameters& p);
  OptimiserState SaveState() const;
  // Throws Error(kLayoutMismatch) for another kind, layout or length.
  void LoadState(const OptimiserState& state);

  int64_t step() const { return step_; }
  const AdamConfig& config() const { return config_; }
  void set_learning_rate(float lr) { config_.learning_rate = lr; }
  const Vector& first_moment() const { return m_; }
  const Vector& second_moment() const { return v_; }

 private:
  Layout layout_;
  uint64_t hash_;
  AdamConfig config_;
  Vector m_, v_;
  int64_t step_ = 0;
};

// theta -= lr * (velocity = momentum * velocity + g + weight_decay * theta).
struct SgdConfig {
  float learning_rate = 1e-2f;
  float momentum = 0.0f;
  float weight_decay = 0.0f;
};

class Sgd {
 public:
  Sgd(const Layout& layout, const SgdConfig& config);
  void Step(Parameters& p);
  OptimiserState SaveState() const;
  void LoadState(const OptimiserState& state);
  int64_t step() const { return step_; }

 private:
  Layout layout_;
  uint64_t hash_;
  SgdConfig config_;
  Vector velocity_;
  int64_t step_ = 0;
};

// Scales the gradients of all given parameter sets together so their joint L2 norm is at most
// max_norm (PyTorch's clip_grad_norm_). Returns the norm before clipping.
float ClipGradNorm(std::initializer_list<Parameters*> params, float max_norm);
inline float ClipGradNorm(Parameters& p, float max_norm) { return ClipGradNorm({&p}, max_norm); }

// L2 regularisation: adds lambda * theta to the gradient and returns the loss term
// 0.5 * lambda * |theta|^2 (DDPGfD's lambda2 L2reg).
double AddL2Regularisation(Parameters& p, float lambda);

// Target networks: target <- tau * online + (1 - tau) * target. Throws Error(kLayoutMismatch)
// when the layouts differ.
void PolyakUpdate(const Parameters& online, Parameters& target, float tau);

}  // namespace apprentice::nets
