#include "core/envs/sparse_reward.h"

#include <utility>

#include "core/common/error.h"

namespace apprentice::envs {

SparseRewardEnv::SparseRewardEnv(std::unique_ptr<Env> inner, Probe probe, std::string name)
    : inner_(std::move(inner)), probe_(std::move(probe)), spec_(inner_->spec()) {
  spec_.name = std::move(name);
}

void SparseRewardEnv::Reset(uint64_t seed, std::span<float> obs) {
  inner_->Reset(seed, obs);
  ResetRule(probe_(*inner_));
}

StepResult SparseRewardEnv::Step(std::span<const float> action, std::span<float> obs) {
  StepResult result = inner_->Step(action, obs);
  result.reward = ApplyRule(probe_(*inner_), result);
  return result;
}

GoalSparse::GoalSparse(std::unique_ptr<Env> inner, Probe distance, double threshold, int steps,
                       std::string name)
    : SparseRewardEnv(std::move(inner), std::move(distance), std::move(name)),
      threshold_(threshold),
      steps_(steps) {
  if (steps_ < 1) throw Error(ErrorCode::kConfig, spec().name + ": sparse_steps must be >= 1");
}

std::unique_ptr<Env> GoalSparse::Clone() const {
  return std::make_unique<GoalSparse>(CloneInner(), probe(), threshold_, steps_, spec().name);
}

void GoalSparse::ResetRule(double) { count_ = 0; }

double GoalSparse::ApplyRule(double value, StepResult& result) {
  count_ = value <= threshold_ ? count_ + 1 : 0;
  if (count_ < steps_) return 0.0;
  result.terminated = true;
  result.success = true;
  return 1.0;
}

StayUpSparse::StayUpSparse(std::unique_ptr<Env> inner, Probe up, int steps, std::string name)
    : SparseRewardEnv(std::move(inner), std::move(up), std::move(name)), steps_(steps) {
  if (steps_ < 1) throw Error(ErrorCode::kConfig, spec().name + ": sparse_steps must be >= 1");
}

std::unique_ptr<Env> StayUpSparse::Clone() const {
  return std::make_unique<StayUpSparse>(CloneInner(), probe(), steps_, spec().name);
}

void StayUpSparse::ResetRule(double) {
  count_ = 0;
  paid_ = false;
}

double StayUpSparse::ApplyRule(double value, StepResult& result) {
  count_ = value >= 0.5 ? count_ + 1 : 0;
  result.success = result.success || paid_ || count_ >= steps_;
  if (paid_ || count_ < steps_) return 0.0;
  paid_ = true;
  return 1.0;
}

ProgressSparse::ProgressSparse(std::unique_ptr<Env> inner, Probe x, double k, std::string name)
    : SparseRewardEnv(std::move(inner), std::move(x), std::move(name)), k_(k) {
  if (!(k_ > 0.0)) throw Error(ErrorCode::kConfig, spec().name + ": sparse_k must be positive");
}

std::unique_ptr<Env> ProgressSparse::Clone() const {
  return std::make_unique<ProgressSparse>(CloneInner(), probe(), k_, spec().name);
}

void ProgressSparse::ResetRule(double value) { next_mark_ = value + k_; }

double ProgressSparse::ApplyRule(double value, StepResult&) {
  double reward = 0.0;
  // A fast step may pass several marks; each pays once.
  while (value >= next_mark_) {
    reward += 1.0;
    next_mark_ += k_;
  }
  return reward;
}

ThresholdSparse::ThresholdSparse(std::unique_ptr<Env> inner, Probe value, double threshold,
                                 std::string name)
    : SparseRewardEnv(std::move(inner), std::move(value), std::move(name)), threshold_(threshold) {}

std::unique_ptr<Env> ThresholdSparse::Clone() const {
  return std::make_unique<ThresholdSparse>(CloneInner(), probe(), threshold_, spec().name);
}

double ThresholdSparse::ApplyRule(double value, StepResult&) {
  return value > threshold_ ? 1.0 : 0.0;
}

}  // namespace apprentice::envs
