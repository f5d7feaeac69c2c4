#include "core/envs/swimmer.h"

#include <utility>

namespace apprentice::envs {
namespace {

PlanarLocomotionOptions Options() {
  PlanarLocomotionOptions o;
  o.joints = {"slider1", "slider2", "free_body_rot", "motor1_rot", "motor2_rot"};
  o.excluded_positions = 2;
  o.ctrl_weight = 1e-4;
  o.qpos_noise = o.qvel_noise = 0.1;
  return o;
}

}  // namespace

Swimmer::Swimmer(const Config& config) : Swimmer(config, LoadTaskModel("swimmer", config)) {}

Swimmer::Swimmer(const Config& config, LoadedModel model)
    : PlanarLocomotionEnv(BoxSpec("swimmer", 8, 2, -1, 1, 1000), config, std::move(model), 4,
                          Options()) {}

std::unique_ptr<Env> Swimmer::Clone() const {
  return std::make_unique<Swimmer>(config(), loaded_model());
}

}  // namespace apprentice::envs
