// Reacher (Gymnasium v5): obs 10 = [cos q0, cos q1, sin q0, sin q1, target x, target y, q̇0, q̇1,
// (fingertip − target) x, y]; act 2 in [-1, 1]; reward −‖fingertip − target‖ − ‖a‖² (on the
// state after the step, as v5 fixed); never terminates; 50 steps. Reset: arm angles qpos0 +
// U(±0.1), velocities U(±0.005), target uniform in the disc of radius 0.2.
// Needs joints joint0, joint1, target_x, target_y and bodies fingertip, target.
#pragma once

#include <memory>

#include "core/common/config.h"
#include "core/envs/mujoco_env.h"

namespace apprentice::envs {

class Reacher final : public MujocoEnv {
 public:
  explicit Reacher(const Config& config = Config());
  Reacher(const Config& config, LoadedModel model);
  std::unique_ptr<Env> Clone() const override;
  // ‖fingertip − target‖ now: what the TYPE1 sparse reward thresholds.
  double fingertip_distance() const;

 private:
  void ResetState(Rng& rng) override;
  StepResult Advance(std::span<const float> action) override;
  void Observe(std::span<float> obs) const override;

  JointRef joint0_;
  JointRef joint1_;
  JointRef target_x_;
  JointRef target_y_;
  int fingertip_;
  int target_;
};

}  // namespace apprentice::envs
