#include "core/envs/hopper.h"

#include <cmath>
#include <utility>

namespace apprentice::envs {
namespace {

PlanarLocomotionOptions Options() {
  PlanarLocomotionOptions o;
  o.joints = {"rootx", "rootz", "rooty", "thigh_joint", "leg_joint", "foot_joint"};
  o.excluded_positions = 1;
  o.ctrl_weight = 1e-3;
  o.healthy_reward = 1.0;
  o.velocity_clip = 10.0;
  o.qpos_noise = o.qvel_noise = 5e-3;
  return o;
}

}  // namespace

Hopper::Hopper(const Config& config) : Hopper(config, LoadTaskModel("hopper", config)) {}

Hopper::Hopper(const Config& config, LoadedModel model)
    : PlanarLocomotionEnv(BoxSpec("hopper", 11, 3, -1, 1, 1000), config, std::move(model), 4,
                          Options()) {}

std::unique_ptr<Env> Hopper::Clone() const {
  return std::make_unique<Hopper>(config(), loaded_model());
}

bool Hopper::IsHealthy() const {
  const double z = qpos_of(1);
  const double angle = qpos_of(2);
  const mjData* d = data();
  for (size_t j = 2; j < joints().size(); ++j) {
    if (!(std::abs(d->qpos[joints()[j].qpos]) < 100.0)) return false;
  }
  for (const JointRef& j : joints()) {
    if (!(std::abs(d->qvel[j.dof]) < 100.0)) return false;
  }
  return z > 0.7 && std::abs(angle) < 0.2;
}

}  // namespace apprentice::envs
