#include "core/nets/gaussian_policy.h"

#include <fmt/format.h>

#include <cmath>

#include "core/common/error.h"

namespace apprentice::nets {
namespace {

constexpr float kHalfLog2Pi = 0.91893853320467274f;  // 0.5 * log(2 pi)

}  // namespace

GaussianPolicy::GaussianPolicy(const GaussianPolicySpec& spec, uint64_t seed) : spec_(spec) {
  if (spec.act_dim <= 0 || !(spec.min_log_std < spec.max_log_std)) {
    throw Error(ErrorCode::kInvalidArgument,
                "gaussian policy: act_dim must be > 0 and min_log_std < max_log_std");
  }
  const bool dependent = spec.log_std_mode == LogStdMode::kStateDependent;
  Layout layout;
  mlp_ = Mlp(MlpSpec{spec.obs_dim, spec.hidden, dependent ? 2 * spec.act_dim : spec.act_dim,
                     spec.activation, Activation::kIdentity},
             "pi.", layout);
  if (!dependent) log_std_tensor_ = layout.Add("pi.log_std", spec.act_dim, 1);
  params_ = Parameters(std::move(layout));
  std::mt19937_64 rng(seed);
  mlp_.Init(params_, rng, spec.output_init_scale);
  if (dependent) {
    // The log_std rows of the last bias start at initial_log_std.
    MatrixMap bias = params_.tensor(2 * mlp_.num_layers() - 1);
    bias.bottomRows(spec.act_dim).setConstant(spec.initial_log_std);
  } else {
    params_.tensor(log_std_tensor_).setConstant(spec.initial_log_std);
  }
}

void GaussianPolicy::Forward(const MatrixRef& obs) {
  const Matrix& y = mlp_.Forward(params_, obs);
  const Eigen::Index batch = y.cols();
  const int a = spec_.act_dim;
  mean_ = y.topRows(a);
  if (log_std_tensor_ >= 0) {
    log_std_ = params_.tensor(log_std_tensor_).replicate(1, batch);
  } else {
    log_std_ = y.bottomRows(a).cwiseMax(spec_.min_log_std).cwiseMin(spec_.max_log_std);
  }
  inv_var_.resize(a, batch);
  inv_var_ = (-2.0f * log_std_.array()).exp();
}

void GaussianPolicy::LogProb(const MatrixRef& actions, RowVector& out) const {
  out.resize(actions.cols());
  out = (-0.5f * (actions - mean_).array().square() * inv_var_.array() - log_std_.array() -
         kHalfLog2Pi)
            .colwise()
            .sum();
}

void GaussianPolicy::Entropy(RowVector& out) const {
  out.resize(log_std_.cols());
  out = (log_std_.array() + (0.5f + kHalfLog2Pi)).colwise().sum();
}

void GaussianPolicy::Sample(std::mt19937_64& rng, Matrix& actions) const {
  std::normal_distribution<float> normal;
  actions.resize(mean_.rows(), mean_.cols());
  for (Eigen::Index j = 0; j < mean_.cols(); ++j) {
    for (Eigen::Index i = 0; i < mean_.rows(); ++i) {
      actions(i, j) = mean_(i, j) + std::exp(log_std_(i, j)) * normal(rng);
    }
  }
}

void GaussianPolicy::Backward(const MatrixRef& actions, const RowVectorRef& d_logp,
                              const RowVectorRef& d_entropy) {
  const Eigen::Index batch = mean_.cols();
  if (actions.rows() != mean_.rows() || actions.cols() != batch || d_logp.cols() != batch ||
      d_entropy.cols() != batch) {
    throw Error(ErrorCode::kInvalidArgument, "gaussian policy: Backward shapes do not fit");
  }
  // dlogp/dmean = (a - mean)/var; dlogp/dlog_std = (a - mean)^2/var - 1; dH/dlog_std = 1.
  d_mean_.resize(mean_.rows(), batch);
  d_log_std_.resize(mean_.rows(), batch);
  d_mean_ = (actions - mean_).cwiseProduct(inv_var_);
  d_log_std_ = (d_mean_.array() * (actions - mean_).array() - 1.0f).rowwise() * d_logp.array() +
               d_entropy.replicate(mean_.rows(), 1).array();
  d_mean_.array().rowwise() *= d_logp.array();
  BackwardInto(d_mean_, d_log_std_, params_.grad_data());
}

void GaussianPolicy::BackwardMeanLogStd(const MatrixRef& d_mean, const MatrixRef& d_log_std) {
  BackwardInto(d_mean, d_log_std, params_.grad_data());
}

void GaussianPolicy::BackwardInto(const MatrixRef& d_mean, const MatrixRef& d_log_std,
                                  float* grads) {
  const int a = spec_.act_dim;
  if (log_std_tensor_ >= 0) {
    mlp_.Backward(params_, d_mean, GradMode::kParams, grads);
    VectorMap g(grads + params_.layout().tensor(log_std_tensor_).offset, a);
    g += d_log_std.rowwise().sum();
    return;
  }
  const Matrix& y = mlp_.output();
  dy_.resize(2 * a, d_mean.cols());
  dy_.topRows(a) = d_mean;
  // The clamp passes no gradient outside [min, max].
  dy_.bottomRows(a) =
      (y.bottomRows(a).array() > spec_.min_log_std && y.bottomRows(a).array() < spec_.max_log_std)
          .select(d_log_std, 0.0f);
  mlp_.Backward(params_, dy_, GradMode::kParams, grads);
}

void GaussianPolicy::FisherVectorProduct(const Eigen::Ref<const Vector>& v, float damping,
                                         Vector& out) {
  if (v.size() != params_.size()) {
    throw Error(ErrorCode::kLayoutMismatch,
                fmt::format("gaussian policy: Fisher-vector product of a {}-vector, the policy "
                            "has {} parameters",
                            v.size(), params_.size()));
  }
  const int a = spec_.act_dim;
  const Eigen::Index batch = mean_.cols();
  const Matrix& jv = mlp_.Jvp(params_, v.data());
  // The Fisher metric of a diagonal Gaussian in (mean, log_std) is diag(1/var, 2).
  d_mean_.resize(a, batch);
  d_log_std_.resize(a, batch);
  d_mean_ = jv.topRows(a).cwiseProduct(inv_var_) / static_cast<float>(batch);
  if (log_std_tensor_ >= 0) {
    ConstVectorMap vls(v.data() + params_.layout().tensor(log_std_tensor_).offset, a);
    d_log_std_ = (2.0f / static_cast<float>(batch)) * vls.replicate(1, batch);
  } else {
    const Matrix& y = mlp_.output();
    d_log_std_ =
        (y.bottomRows(a).array() > spec_.min_log_std && y.bottomRows(a).array() < spec_.max_log_std)
            .select((2.0f / static_cast<float>(batch)) * jv.bottomRows(a), 0.0f);
  }
  fvp_grads_.setZero(params_.size());
  BackwardInto(d_mean_, d_log_std_, fvp_grads_.data());
  out = fvp_grads_ + damping * v;
}

}  // namespace apprentice::nets
