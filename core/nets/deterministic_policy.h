// Deterministic policy for DDPG/TD3/DDPGfD: a = mid + half * tanh(mlp(s)), mid = (high + low)/2,
// half = (high - low)/2 per action dimension, so every action lies in [low, high]
// (tanh saturates to exactly +-1 in float32 for large inputs, so the bounds themselves occur).
//
// Layout: "pi.l<i>.w", "pi.l<i>.b". Batches are columns: obs is obs_dim x B, actions act_dim x B.
// A target network is a copy (DeterministicPolicy target = policy;) kept close with PolyakUpdate.
// Not thread-safe (the Mlp workspace is per object).
#pragma once

#include <cstdint>
#include <vector>

#include "core/nets/mlp.h"

namespace apprentice::nets {

struct DeterministicPolicySpec {
  int obs_dim = 0;
  int act_dim = 0;
  std::vector<int> hidden{256, 256};
  Activation activation = Activation::kRelu;
  std::vector<float> action_low;   // act_dim values; empty means -1
  std::vector<float> action_high;  // act_dim values; empty means +1
  float output_init_scale = 1.0f;  // scale of the last layer's initial weights
};

class DeterministicPolicy {
 public:
  DeterministicPolicy() = default;
  // Throws Error(kInvalidArgument) when bounds have the wrong length or low >= high.
  DeterministicPolicy(const DeterministicPolicySpec& spec, uint64_t seed);

  const Matrix& Forward(const MatrixRef& obs);  // act_dim x B actions in [low, high]
  const Matrix& actions() const { return actions_; }
  // d_actions: dL/da (act_dim x B) for the last Forward; parameter gradients accumulate.
  void Backward(const MatrixRef& d_actions);

  Parameters& parameters() { return params_; }
  const Parameters& parameters() const { return params_; }
  const Mlp& mlp() const { return mlp_; }
  const Vector& action_low() const { return low_; }
  const Vector& action_high() const { return high_; }
  int obs_dim() const { return mlp_.input_dim(); }
  int act_dim() const { return mlp_.output_dim(); }

 private:
  Parameters params_;
  Mlp mlp_;
  Vector low_, high_, mid_, half_;
  Matrix actions_;
  Matrix d_tanh_;
};

}  // namespace apprentice::nets
