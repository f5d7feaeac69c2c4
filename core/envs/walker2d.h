// Walker2d (Gymnasium v5): obs 17 = 8 positions (all but rootx) + 9 velocities clipped to ±10;
// act 6 in [-1, 1]; reward Δx/dt + 1 (healthy) − 1e-3‖a‖²; terminates when z ∉ (0.8, 2) or the
// torso angle ∉ (−1, 1).
#pragma once

#include <memory>

#include "core/common/config.h"
#include "core/envs/planar_locomotion.h"

namespace apprentice::envs {

// Joints needed: rootx, rootz, rooty, thigh_joint, leg_joint, foot_joint, thigh_left_joint,
// leg_left_joint, foot_left_joint.
class Walker2d final : public PlanarLocomotionEnv {
 public:
  // Loads the embedded model, or config "model_path".
  explicit Walker2d(const Config& config = Config());
  Walker2d(const Config& config, LoadedModel model);
  std::unique_ptr<Env> Clone() const override;

 private:
  bool IsHealthy() const override;
};

}  // namespace apprentice::envs
