#include "core/nets/discriminator.h"

#include <fmt/format.h>

#include "core/common/error.h"

namespace apprentice::nets {

Discriminator::Discriminator(const DiscriminatorSpec& spec, uint64_t seed)
    : obs_dim_(spec.obs_dim), act_dim_(spec.act_dim) {
  Layout layout;
  mlp_ = Mlp(
      MlpSpec{spec.obs_dim + spec.act_dim, spec.hidden, 1, spec.activation, Activation::kIdentity},
      "d.", layout);
  params_ = Parameters(std::move(layout));
  std::mt19937_64 rng(seed);
  mlp_.Init(params_, rng);
}

ConstRowVectorMap Discriminator::Forward(const MatrixRef& obs, const MatrixRef& act) {
  if (obs.rows() != obs_dim_ || act.rows() != act_dim_ || obs.cols() != act.cols()) {
    throw Error(ErrorCode::kInvalidArgument,
                fmt::format("discriminator: obs {}x{} and act {}x{} do not fit {} + {}", obs.rows(),
                            obs.cols(), act.rows(), act.cols(), obs_dim_, act_dim_));
  }
  Matrix& x = mlp_.input(static_cast<int>(obs.cols()));
  x.topRows(obs_dim_) = obs;
  x.bottomRows(act_dim_) = act;
  const Matrix& logits = mlp_.Forward(params_);
  return ConstRowVectorMap(logits.data(), logits.cols());
}

void Discriminator::Backward(const RowVectorRef& d_logits) {
  mlp_.Backward(params_, ConstMatrixMap(d_logits.data(), 1, d_logits.cols()), GradMode::kParams,
                params_.grad_data());
}

}  // namespace apprentice::nets
