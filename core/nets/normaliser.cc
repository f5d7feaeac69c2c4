#include "core/nets/normaliser.h"

#include <fmt/format.h>

#include "core/common/error.h"

namespace apprentice::nets {

RunningNormaliser::RunningNormaliser(int dim, float clip, float epsilon, float min_std)
    : mean_(Eigen::VectorXd::Zero(dim)),
      m2_(Eigen::VectorXd::Zero(dim)),
      clip_(clip),
      epsilon_(epsilon),
      min_std_(min_std) {
  Refresh();
}

void RunningNormaliser::Update(const MatrixRef& batch) {
  if (batch.rows() != dim()) {
    throw Error(ErrorCode::kInvalidArgument,
                fmt::format("normaliser: batch has {} rows, dim is {}", batch.rows(), dim()));
  }
  if (batch.cols() == 0) return;
  const Eigen::MatrixXd x = batch.cast<double>();
  const Eigen::VectorXd mean = x.rowwise().mean();
  const Eigen::VectorXd m2 = (x.colwise() - mean).rowwise().squaredNorm();
  Combine(mean, m2, static_cast<double>(batch.cols()));
}

void RunningNormaliser::Merge(const RunningNormaliser& other) {
  if (other.dim() != dim()) {
    throw Error(ErrorCode::kLayoutMismatch,
                fmt::format("normaliser: cannot merge dim {} into dim {}", other.dim(), dim()));
  }
  Combine(other.mean_, other.m2_, other.count_);
}

void RunningNormaliser::Merge(const NormaliserState& other) {
  if (static_cast<int>(other.mean.size()) != dim() || static_cast<int>(other.var.size()) != dim() ||
      other.count < 0) {
    throw Error(ErrorCode::kLayoutMismatch,
                fmt::format("normaliser: cannot merge statistics of {} means, {} variances and "
                            "count {} into dim {}",
                            other.mean.size(), other.var.size(), other.count, dim()));
  }
  const Eigen::VectorXd mean = Eigen::Map<const Vector>(other.mean.data(), dim()).cast<double>();
  const Eigen::VectorXd m2 =
      Eigen::Map<const Vector>(other.var.data(), dim()).cast<double>() * other.count;
  Combine(mean, m2, other.count);
}

void RunningNormaliser::Combine(const Eigen::VectorXd& mean, const Eigen::VectorXd& m2,
                                double count) {
  if (count <= 0) return;
  const double total = count_ + count;
  const Eigen::VectorXd delta = mean - mean_;
  mean_ += delta * (count / total);
  m2_ += m2 + delta.cwiseAbs2() * (count_ * count / total);
  count_ = total;
  Refresh();
}

Eigen::VectorXd RunningNormaliser::var() const {
  if (count_ <= 0) return Eigen::VectorXd::Ones(dim());
  return m2_ / count_;
}

void RunningNormaliser::Refresh() {
  shift_ = mean_.cast<float>();
  const double floor = double{min_std_};
  inv_std_ = (var().array() + double{epsilon_}).sqrt().max(floor).inverse().cast<float>();
}

void RunningNormaliser::Normalise(const MatrixRef& in, Matrix& out) const {
  if (in.rows() != dim()) {
    throw Error(ErrorCode::kInvalidArgument,
                fmt::format("normaliser: input has {} rows, dim is {}", in.rows(), dim()));
  }
  out.resize(in.rows(), in.cols());
  out = ((in.colwise() - shift_).array().colwise() * inv_std_.array())
            .cwiseMax(-clip_)
            .cwiseMin(clip_);
}

NormaliserState RunningNormaliser::state() const {
  NormaliserState s;
  const Eigen::VectorXf mean = mean_.cast<float>();
  const Eigen::VectorXf var = this->var().cast<float>();
  s.mean.assign(mean.data(), mean.data() + mean.size());
  s.var.assign(var.data(), var.data() + var.size());
  s.count = count_;
  return s;
}

void RunningNormaliser::SetState(const NormaliserState& state) {
  RunningNormaliser fresh(dim(), clip_, epsilon_, min_std_);
  fresh.Merge(state);
  *this = fresh;
}

}  // namespace apprentice::nets
