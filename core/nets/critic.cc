#include "core/nets/critic.h"

#include <fmt/format.h>

#include "core/common/error.h"

namespace apprentice::nets {

QCritic::QCritic(const CriticSpec& spec, uint64_t seed)
    : obs_dim_(spec.obs_dim), act_dim_(spec.act_dim) {
  if (spec.act_dim <= 0) throw Error(ErrorCode::kInvalidArgument, "q critic: act_dim must be > 0");
  Layout layout;
  mlp_ = Mlp(
      MlpSpec{spec.obs_dim + spec.act_dim, spec.hidden, 1, spec.activation, Activation::kIdentity},
      "q.", layout);
  params_ = Parameters(std::move(layout));
  std::mt19937_64 rng(seed);
  mlp_.Init(params_, rng, spec.output_init_scale);
}

ConstRowVectorMap QCritic::Forward(const MatrixRef& obs, const MatrixRef& act) {
  if (obs.rows() != obs_dim_ || act.rows() != act_dim_ || obs.cols() != act.cols()) {
    throw Error(ErrorCode::kInvalidArgument,
                fmt::format("q critic: obs {}x{} and act {}x{} do not fit obs_dim {} act_dim {}",
                            obs.rows(), obs.cols(), act.rows(), act.cols(), obs_dim_, act_dim_));
  }
  Matrix& x = mlp_.input(static_cast<int>(obs.cols()));
  x.topRows(obs_dim_) = obs;
  x.bottomRows(act_dim_) = act;
  const Matrix& q = mlp_.Forward(params_);
  return ConstRowVectorMap(q.data(), q.cols());
}

const Matrix& QCritic::Backward(const RowVectorRef& dq, GradMode mode) {
  // A row vector is a contiguous 1 x B matrix: view it as one (no copy).
  const Matrix& dx =
      mlp_.Backward(params_, ConstMatrixMap(dq.data(), 1, dq.cols()), mode, params_.grad_data());
  if (mode == GradMode::kParams) return empty_;
  d_action_ = dx.bottomRows(act_dim_);
  return d_action_;
}

ValueFunction::ValueFunction(const CriticSpec& spec, uint64_t seed) {
  Layout layout;
  mlp_ = Mlp(MlpSpec{spec.obs_dim, spec.hidden, 1, spec.activation, Activation::kIdentity}, "v.",
             layout);
  params_ = Parameters(std::move(layout));
  std::mt19937_64 rng(seed);
  mlp_.Init(params_, rng, spec.output_init_scale);
}

ConstRowVectorMap ValueFunction::Forward(const MatrixRef& obs) {
  const Matrix& v = mlp_.Forward(params_, obs);
  return ConstRowVectorMap(v.data(), v.cols());
}

void ValueFunction::Backward(const RowVectorRef& dv) {
  mlp_.Backward(params_, ConstMatrixMap(dv.data(), 1, dv.cols()), GradMode::kParams,
                params_.grad_data());
}

}  // namespace apprentice::nets
