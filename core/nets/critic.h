// Critics: QCritic Q(s, a) for DDPG/TD3/DDPGfD and ValueFunction V(s) for PPO/TRPO/POfD.
//
// QCritic's MLP input is the stacked column [s; a] (obs_dim + act_dim rows), output 1 x B.
// Backward also yields grad_a Q (act_dim x B), which the DDPG actor update chains into the policy
// and DDPGfD's priority term lambda3*|grad_a Q|^2 needs per sample; use GradMode::kInputOnly when
// only that is wanted (the critic's weight-gradient GEMMs are then skipped).
// TD3's twin critics are two QCritic objects built with different seeds; targets are copies kept
// close with PolyakUpdate. Layout: "q.l<i>.{w,b}" / "v.l<i>.{w,b}". Not thread-safe.
#pragma once

#include <cstdint>
#include <vector>

#include "core/nets/mlp.h"

namespace apprentice::nets {

struct CriticSpec {
  int obs_dim = 0;
  int act_dim = 0;  // ignored by ValueFunction
  std::vector<int> hidden{256, 256};
  Activation activation = Activation::kRelu;
  float output_init_scale = 1.0f;
};

class QCritic {
 public:
  QCritic() = default;
  QCritic(const CriticSpec& spec, uint64_t seed);

  // obs: obs_dim x B, act: act_dim x B. Returns Q (1 x B), a view valid until the next Forward.
  ConstRowVectorMap Forward(const MatrixRef& obs, const MatrixRef& act);
  // dq: dL/dQ (1 x B) for the last Forward. Parameter gradients accumulate (unless kInputOnly);
  // returns dL/da (act_dim x B) for kParamsAndInput and kInputOnly, an empty matrix otherwise.
  const Matrix& Backward(const RowVectorRef& dq, GradMode mode);
  const Matrix& action_gradient() const { return d_action_; }

  Parameters& parameters() { return params_; }
  const Parameters& parameters() const { return params_; }
  const Mlp& mlp() const { return mlp_; }
  int obs_dim() const { return obs_dim_; }
  int act_dim() const { return act_dim_; }

 private:
  Parameters params_;
  Mlp mlp_;
  int obs_dim_ = 0, act_dim_ = 0;
  Matrix d_action_;
  Matrix empty_;
};

class ValueFunction {
 public:
  ValueFunction() = default;
  ValueFunction(const CriticSpec& spec, uint64_t seed);

  ConstRowVectorMap Forward(const MatrixRef& obs);  // V (1 x B), valid until the next Forward
  void Backward(const RowVectorRef& dv);            // dL/dV (1 x B); parameter gradients accumulate

  Parameters& parameters() { return params_; }
  const Parameters& parameters() const { return params_; }
  const Mlp& mlp() const { return mlp_; }

 private:
  Parameters params_;
  Mlp mlp_;
};

}  // namespace apprentice::nets
