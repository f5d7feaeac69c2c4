#include "core/nets/deterministic_policy.h"

#include <fmt/format.h>

#include "core/common/error.h"

namespace apprentice::nets {
namespace {

Vector Bound(const std::vector<float>& v, int dim, float fallback, const char* what) {
  if (v.empty()) return Vector::Constant(dim, fallback);
  if (static_cast<int>(v.size()) != dim) {
    throw Error(
        ErrorCode::kInvalidArgument,
        fmt::format("deterministic policy: {} has {} values, act_dim is {}", what, v.size(), dim));
  }
  return ConstVectorMap(v.data(), dim);
}

}  // namespace

DeterministicPolicy::DeterministicPolicy(const DeterministicPolicySpec& spec, uint64_t seed) {
  Layout layout;
  mlp_ = Mlp(MlpSpec{spec.obs_dim, spec.hidden, spec.act_dim, spec.activation, Activation::kTanh},
             "pi.", layout);
  params_ = Parameters(std::move(layout));
  low_ = Bound(spec.action_low, spec.act_dim, -1.0f, "action_low");
  high_ = Bound(spec.action_high, spec.act_dim, 1.0f, "action_high");
  if (!(low_.array() < high_.array()).all()) {
    throw Error(ErrorCode::kInvalidArgument, "deterministic policy: action_low must be < high");
  }
  mid_ = (high_ + low_) / 2;
  half_ = (high_ - low_) / 2;
  std::mt19937_64 rng(seed);
  mlp_.Init(params_, rng, spec.output_init_scale);
}

const Matrix& DeterministicPolicy::Forward(const MatrixRef& obs) {
  const Matrix& t = mlp_.Forward(params_, obs);
  actions_.resize(t.rows(), t.cols());
  actions_ = (t.array().colwise() * half_.array()).colwise() + mid_.array();
  return actions_;
}

void DeterministicPolicy::Backward(const MatrixRef& d_actions) {
  d_tanh_.resize(d_actions.rows(), d_actions.cols());
  d_tanh_ = d_actions.array().colwise() * half_.array();
  mlp_.Backward(params_, d_tanh_, GradMode::kParams, params_.grad_data());
}

}  // namespace apprentice::nets
