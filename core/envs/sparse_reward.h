// POfD's sparse-reward variants as wrappers around a dense task. The wrapper replaces reward with
// the sparse signal and always passes the inner task's dense_reward through unchanged, so the
// same run can be evaluated (and dense experts trained) on the dense return.
//
//   TYPE1 GoalSparse      +1 (and terminated, success) once probe ≤ threshold has held for
//                         `steps` consecutive steps (MountainCar goal; Reacher within 0.01 ×5).
//   TYPE2 StayUpSparse    +1 once, on the step the probe has been "up" (≥ 0.5) for `steps`
//                         consecutive steps (CartPole, 200); success from then on.
//   TYPE3 ProgressSparse  +1 each time the probe (torso x) passes the next mark; marks are at
//                         x_reset + k, x_reset + 2k, ... (relative to the reset position so reset
//                         noise cannot hand out a free point).
//   TYPE4 ThresholdSparse +1 on every step the probe exceeds threshold (cos θ1 > 0.89).
#pragma once

#include <functional>
#include <memory>
#include <span>
#include <string>

#include "core/envs/env.h"

namespace apprentice::envs {

// Reads the scalar a rule watches from the wrapped task, after each Reset and Step. Called with
// the inner Env; for a task type T it is typically [](const Env& e) {
// return static_cast<const T&>(e).some_quantity(); }.
using Probe = std::function<double(const Env&)>;

// Invariant: spec() equals the inner spec except for the name; terminated/truncated/success of
// the inner step are kept (a rule may only add terminated and success).
class SparseRewardEnv : public Env {
 public:
  const EnvSpec& spec() const final { return spec_; }
  void Reset(uint64_t seed, std::span<float> obs) final;
  StepResult Step(std::span<const float> action, std::span<float> obs) final;
  int elapsed_steps() const final { return inner_->elapsed_steps(); }
  const Env& inner() const { return *inner_; }
  Env& inner() { return *inner_; }

 protected:
  SparseRewardEnv(std::unique_ptr<Env> inner, Probe probe, std::string name);
  // Called after the inner reset with the probe's value.
  virtual void ResetRule(double value) = 0;
  // Returns the sparse reward for this step; may set result.terminated / result.success.
  virtual double ApplyRule(double value, StepResult& result) = 0;
  std::unique_ptr<Env> CloneInner() const { return inner_->Clone(); }
  const Probe& probe() const { return probe_; }

 private:
  std::unique_ptr<Env> inner_;
  Probe probe_;
  EnvSpec spec_;
};

class GoalSparse final : public SparseRewardEnv {
 public:
  GoalSparse(std::unique_ptr<Env> inner, Probe distance, double threshold, int steps,
             std::string name);
  std::unique_ptr<Env> Clone() const override;

 private:
  void ResetRule(double value) override;
  double ApplyRule(double value, StepResult& result) override;
  double threshold_;
  int steps_;
  int count_ = 0;
};

class StayUpSparse final : public SparseRewardEnv {
 public:
  StayUpSparse(std::unique_ptr<Env> inner, Probe up, int steps, std::string name);
  std::unique_ptr<Env> Clone() const override;

 private:
  void ResetRule(double value) override;
  double ApplyRule(double value, StepResult& result) override;
  int steps_;
  int count_ = 0;
  bool paid_ = false;
};

class ProgressSparse final : public SparseRewardEnv {
 public:
  ProgressSparse(std::unique_ptr<Env> inner, Probe x, double k, std::string name);
  std::unique_ptr<Env> Clone() const override;
  double next_mark() const { return next_mark_; }

 private:
  void ResetRule(double value) override;
  double ApplyRule(double value, StepResult& result) override;
  double k_;
  double next_mark_ = 0.0;
};

class ThresholdSparse final : public SparseRewardEnv {
 public:
  ThresholdSparse(std::unique_ptr<Env> inner, Probe value, double threshold, std::string name);
  std::unique_ptr<Env> Clone() const override;

 private:
  void ResetRule(double) override {}
  double ApplyRule(double value, StepResult& result) override;
  double threshold_;
};

}  // namespace apprentice::envs
