// Hopper (Gymnasium v5): obs 11 = [rootz, rooty, thigh, leg, foot] positions + 6 velocities clipped
// to ±10; act 3 in [-1, 1]; reward Δx/dt + 1 (healthy) − 1e-3‖a‖²; terminates when unhealthy:
// z ≤ 0.7, |angle| ≥ 0.2, or any of state[2:] (positions after rootz, all velocities) ≥ 100.
#pragma once

#include <memory>

#include "core/common/config.h"
#include "core/envs/planar_locomotion.h"

namespace apprentice::envs {

// Joints needed: rootx, rootz, rooty, thigh_joint, leg_joint, foot_joint.
class Hopper final : public PlanarLocomotionEnv {
 public:
  // Loads the embedded model, or config "model_path".
  explicit Hopper(const Config& config = Config());
  Hopper(const Config& config, LoadedModel model);
  std::unique_ptr<Env> Clone() const override;

 private:
  bool IsHealthy() const override;
};

}  // namespace apprentice::envs
