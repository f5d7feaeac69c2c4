// InvertedDoublePendulum (Gymnasium v5): obs 9 = [x, sin θ1, sin θ2, cos θ1, cos θ2, clip(ẋ, θ̇1,
// θ̇2, ±10), clip(constraint force on the slider, ±10)]; act 1 in [-1, 1]; reward
// 10·alive − (0.01 tip_x² + (tip_z − 2)²) − (1e-3 θ̇1² + 5e-3 θ̇2²); terminates when tip_z ≤ 1.
// Needs joints slider, hinge, hinge2 and site tip.
#pragma once

#include <memory>

#include "core/common/config.h"
#include "core/envs/mujoco_env.h"

namespace apprentice::envs {

class InvertedDoublePendulum final : public MujocoEnv {
 public:
  explicit InvertedDoublePendulum(const Config& config = Config());
  InvertedDoublePendulum(const Config& config, LoadedModel model);
  std::unique_ptr<Env> Clone() const override;
  // cos θ1 of the lower pole: what the TYPE4 sparse reward thresholds.
  double cos_first_angle() const;

 private:
  void ResetState(Rng& rng) override;
  StepResult Advance(std::span<const float> action) override;
  void Observe(std::span<float> obs) const override;

  JointRef slider_;
  JointRef hinge_;
  JointRef hinge2_;
  int tip_;
  double noise_;
};

}  // namespace apprentice::envs
