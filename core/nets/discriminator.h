// POfD's discriminator D(s, a) = sigmoid(logit(s, a)): the probability that (s, a) comes from the
// demonstrations. The network outputs LOGITS (1 x B); every loss and reward is computed from
// logits with softplus (see losses.h: DiscriminatorLoss, LogSigmoid), so nothing overflows even
// for logits of +-1e30. Input is the stacked column [s; a]; layout "d.l<i>.{w,b}".
// Not thread-safe.
#pragma once

#include <cstdint>
#include <vector>

#include "core/nets/mlp.h"

namespace apprentice::nets {

struct DiscriminatorSpec {
  int obs_dim = 0;
  int act_dim = 0;
  std::vector<int> hidden{100, 100};
  Activation activation = Activation::kTanh;
};

class Discriminator {
 public:
  Discriminator() = default;
  Discriminator(const DiscriminatorSpec& spec, uint64_t seed);

  // Logits (1 x B), a view valid until the next Forward.
  ConstRowVectorMap Forward(const MatrixRef& obs, const MatrixRef& act);
  void Backward(const RowVectorRef& d_logits);  // parameter gradients accumulate

  Parameters& parameters() { return params_; }
  const Parameters& parameters() const { return params_; }
  const Mlp& mlp() const { return mlp_; }

 private:
  Parameters params_;
  Mlp mlp_;
  int obs_dim_ = 0, act_dim_ = 0;
};

}  // namespace apprentice::nets
