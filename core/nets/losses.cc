#include "core/nets/losses.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/common/error.h"

namespace apprentice::nets {
namespace {

void CheckSameSize(const RowVectorRef& a, const RowVectorRef& b, const char* what) {
  if (a.cols() != b.cols()) {
    throw Error(ErrorCode::kInvalidArgument, std::string(what) + ": batch sizes differ");
  }
}

}  // namespace

float Softplus(float x) { return std::max(x, 0.0f) + std::log1p(std::exp(-std::abs(x))); }

void Softplus(const RowVectorRef& x, RowVector& out) {
  out.resize(x.cols());
  out = x.array().max(0.0f) + (-x.array().abs()).exp().log1p();
}

void LogSigmoid(const RowVectorRef& x, RowVector& out) {
  out.resize(x.cols());
  out = -((-x.array()).max(0.0f) + (-x.array().abs()).exp().log1p());
}

float Sigmoid(float x) {
  if (x >= 0) return 1.0f / (1.0f + std::exp(-x));
  const float e = std::exp(x);
  return e / (1.0f + e);
}

double MseLoss(const RowVectorRef& pred, const RowVectorRef& target, RowVector& d_pred,
               float scale) {
  CheckSameSize(pred, target, "MseLoss");
  const auto n = static_cast<float>(pred.cols());
  d_pred.resize(pred.cols());
  d_pred = pred - target;
  const double loss = d_pred.cast<double>().squaredNorm() * scale / n;
  d_pred *= 2.0f * scale / n;
  return loss;
}

double WeightedMseLoss(const RowVectorRef& pred, const RowVectorRef& target,
                       const RowVectorRef& weights, RowVector& d_pred, float scale) {
  CheckSameSize(pred, target, "WeightedMseLoss");
  CheckSameSize(pred, weights, "WeightedMseLoss");
  const auto n = static_cast<float>(pred.cols());
  d_pred.resize(pred.cols());
  d_pred = pred - target;
  const double loss = (d_pred.array().square() * weights.array()).cast<double>().sum() * scale / n;
  d_pred.array() *= weights.array() * (2.0f * scale / n);
  return loss;
}

PpoLossStats PpoClipLoss(const RowVectorRef& logp, const RowVectorRef& old_logp,
                         const RowVectorRef& advantages, float clip, RowVector& d_logp) {
  CheckSameSize(logp, old_logp, "PpoClipLoss");
  CheckSameSize(logp, advantages, "PpoClipLoss");
  const Eigen::Index n = logp.cols();
  d_logp.resize(n);
  PpoLossStats stats;
  for (Eigen::Index i = 0; i < n; ++i) {
    const float log_ratio = logp(i) - old_logp(i);
    const float r = std::exp(log_ratio);
    const float a = advantages(i);
    const float unclipped = -a * r;
    const float clipped = -a * std::clamp(r, 1.0f - clip, 1.0f + clip);
    // Inside the clip range both branches agree (and clip has slope 1); outside, only the
    // unclipped branch carries gradient, and only when it is the larger one.
    const bool use_unclipped = unclipped >= clipped;
    stats.loss += use_unclipped ? unclipped : clipped;
    d_logp(i) = use_unclipped ? unclipped / static_cast<float>(n) : 0.0f;  // d(-a r)/dlogp = -a r
    stats.approx_kl += (r - 1.0f) - log_ratio;
    stats.clip_fraction += std::abs(r - 1.0f) > clip ? 1.0 : 0.0;
  }
  stats.loss /= static_cast<double>(n);
  stats.approx_kl /= static_cast<double>(n);
  stats.clip_fraction /= static_cast<double>(n);
  return stats;
}

double DiscriminatorLoss(const RowVectorRef& expert_logits, const RowVectorRef& agent_logits,
                         RowVector& d_expert, RowVector& d_agent) {
  const Eigen::Index ne = expert_logits.cols();
  const Eigen::Index na = agent_logits.cols();
  if (ne == 0 || na == 0) {
    throw Error(ErrorCode::kInvalidArgument, "DiscriminatorLoss: empty batch");
  }
  d_expert.resize(ne);
  d_agent.resize(na);
  double expert = 0, agent = 0;
  for (Eigen::Index i = 0; i < ne; ++i) {
    expert += Softplus(-expert_logits(i));
    d_expert(i) = -Sigmoid(-expert_logits(i)) / static_cast<float>(ne);
  }
  for (Eigen::Index i = 0; i < na; ++i) {
    agent += Softplus(agent_logits(i));
    d_agent(i) = Sigmoid(agent_logits(i)) / static_cast<float>(na);
  }
  return expert / static_cast<double>(ne) + agent / static_cast<double>(na);
}

void DiagGaussianKl(const MatrixRef& mean_old, const MatrixRef& log_std_old,
                    const MatrixRef& mean_new, const MatrixRef& log_std_new, RowVector& kl,
                    Matrix* d_mean_new, Matrix* d_log_std_new, float scale) {
  if (mean_old.rows() != mean_new.rows() || mean_old.cols() != mean_new.cols() ||
      log_std_old.rows() != mean_old.rows() || log_std_old.cols() != mean_old.cols() ||
      log_std_new.rows() != mean_old.rows() || log_std_new.cols() != mean_old.cols()) {
    throw Error(ErrorCode::kInvalidArgument, "DiagGaussianKl: shapes differ");
  }
  const auto diff = (mean_old - mean_new).array();
  const auto inv_var_new = (-2.0f * log_std_new.array()).exp();
  // t = (s_old^2 + (m_old - m_new)^2) / s_new^2
  const Eigen::ArrayXXf t = ((2.0f * log_std_old.array()).exp() + diff.square()) * inv_var_new;
  kl.resize(mean_old.cols());
  kl = (log_std_new.array() - log_std_old.array() + 0.5f * t - 0.5f).colwise().sum();
  if (d_mean_new != nullptr) *d_mean_new = (-scale) * (diff * inv_var_new).matrix();
  if (d_log_std_new != nullptr) *d_log_std_new = (scale * (1.0f - t)).matrix();
}

}  // namespace apprentice::nets
