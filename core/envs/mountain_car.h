// MountainCar (Gym's classic analytic system): state [position, velocity], position in
// [-1.2, 0.6], velocity in [-0.07, 0.07]; reset position U(-0.6, -0.4), velocity 0.
// Discrete form (POfD, MountainCar-v0): actions {0: push left, 1: none, 2: push right} given
// as one float in [-1, 1] binned into thirds by ContinuousToDiscrete; reward −1 per step;
// terminates at position ≥ 0.5 (with velocity ≥ 0); 200 steps.
// Continuous form (MountainCarContinuous-v0): force = clamp(a) × 0.0015; reward
// −0.1a² (+100 on reaching position ≥ 0.45); 999 steps.
#pragma once

#include <memory>

#include "core/common/config.h"
#include "core/envs/episodic_env.h"

namespace apprentice::envs {

class MountainCar final : public EpisodicEnv {
 public:
  explicit MountainCar(const Config& config = Config(), bool continuous = false);
  std::unique_ptr<Env> Clone() const override;
  double position() const { return position_; }
  double velocity() const { return velocity_; }
  double goal_position() const { return continuous_ ? 0.45 : 0.5; }
  bool at_goal() const { return position_ >= goal_position() && velocity_ >= 0.0; }
  void SetState(double position, double velocity);

 private:
  void ResetState(Rng& rng) override;
  StepResult Advance(std::span<const float> action) override;
  void Observe(std::span<float> obs) const override;

  Config config_;
  bool continuous_;
  double position_ = 0.0;
  double velocity_ = 0.0;
};

}  // namespace apprentice::envs
