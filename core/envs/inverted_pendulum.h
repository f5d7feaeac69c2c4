// InvertedPendulum (Gymnasium v5): obs 4 = [slider, hinge, slider velocity, hinge velocity];
// act 1 in [-3, 3]; reward +1 on every step that does not terminate; terminates when |hinge| >
// 0.2 or the observation is not finite. Joints needed: slider, hinge.
#pragma once

#include <memory>

#include "core/common/config.h"
#include "core/envs/mujoco_env.h"

namespace apprentice::envs {

class InvertedPendulum final : public MujocoEnv {
 public:
  explicit InvertedPendulum(const Config& config = Config());
  InvertedPendulum(const Config& config, LoadedModel model);
  std::unique_ptr<Env> Clone() const override;
  // The pole's hinge angle (rad, 0 = upright), for sparse variants.
  double pole_angle() const { return data()->qpos[hinge_.qpos]; }

 private:
  void ResetState(Rng& rng) override;
  StepResult Advance(std::span<const float> action) override;
  void Observe(std::span<float> obs) const override;

  JointRef slider_;
  JointRef hinge_;
  double noise_;
};

}  // namespace apprentice::envs
