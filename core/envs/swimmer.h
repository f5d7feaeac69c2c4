// Swimmer (Gymnasium v5): obs 8 = 3 positions (all but slider1, slider2) + 5 velocities; act 2
// in [-1, 1]; reward Δx/dt − 1e-4‖a‖²; never terminates.
#pragma once

#include <memory>

#include "core/common/config.h"
#include "core/envs/planar_locomotion.h"

namespace apprentice::envs {

// Joints needed: slider1, slider2, free_body_rot, motor1_rot, motor2_rot.
class Swimmer final : public PlanarLocomotionEnv {
 public:
  // Loads the embedded model, or config "model_path".
  explicit Swimmer(const Config& config = Config());
  Swimmer(const Config& config, LoadedModel model);
  std::unique_ptr<Env> Clone() const override;
};

}  // namespace apprentice::envs
