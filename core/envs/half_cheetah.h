// HalfCheetah (Gymnasium v5): obs 17 = 8 positions (all but rootx) + 9 velocities; act 6 in
// [-1, 1]; reward Δx/dt − 0.1‖a‖²; never terminates (only truncation at 1000).
#pragma once

#include <memory>

#include "core/common/config.h"
#include "core/envs/planar_locomotion.h"

namespace apprentice::envs {

// Joints needed: rootx, rootz, rooty, bthigh, bshin, bfoot, fthigh, fshin, ffoot.
class HalfCheetah final : public PlanarLocomotionEnv {
 public:
  // Loads the embedded model, or config "model_path".
  explicit HalfCheetah(const Config& config = Config());
  HalfCheetah(const Config& config, LoadedModel model);
  std::unique_ptr<Env> Clone() const override;
};

}  // namespace apprentice::envs
