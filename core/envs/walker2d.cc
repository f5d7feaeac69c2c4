#include "core/envs/walker2d.h"

#include <utility>

namespace apprentice::envs {
namespace {

PlanarLocomotionOptions Options() {
  PlanarLocomotionOptions o;
  o.joints = {"rootx",
              "rootz",
              "rooty",
              "thigh_joint",
              "leg_joint",
              "foot_joint",
              "thigh_left_joint",
              "leg_left_joint",
              "foot_left_joint"};
  o.excluded_positions = 1;
  o.ctrl_weight = 1e-3;
  o.healthy_reward = 1.0;
  o.velocity_clip = 10.0;
  o.qpos_noise = o.qvel_noise = 5e-3;
  return o;
}

}  // namespace

Walker2d::Walker2d(const Config& config) : Walker2d(config, LoadTaskModel("walker2d", config)) {}

Walker2d::Walker2d(const Config& config, LoadedModel model)
    : PlanarLocomotionEnv(BoxSpec("walker2d", 17, 6, -1, 1, 1000), config, std::move(model), 4,
                          Options()) {}

std::unique_ptr<Env> Walker2d::Clone() const {
  return std::make_unique<Walker2d>(config(), loaded_model());
}

bool Walker2d::IsHealthy() const {
  const double z = qpos_of(1);
  const double angle = qpos_of(2);
  return z > 0.8 && z < 2.0 && angle > -1.0 && angle < 1.0;
}

}  // namespace apprentice::envs
