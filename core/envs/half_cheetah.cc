#include "core/envs/half_cheetah.h"

#include <utility>

namespace apprentice::envs {
namespace {

PlanarLocomotionOptions Options() {
  PlanarLocomotionOptions o;
  o.joints = {"rootx", "rootz", "rooty", "bthigh", "bshin", "bfoot", "fthigh", "fshin", "ffoot"};
  o.excluded_positions = 1;
  o.ctrl_weight = 0.1;
  o.qpos_noise = 0.1;
  o.qvel_noise = 0.1;
  o.qvel_noise_kind = MujocoEnv::Noise::kNormal;
  return o;
}

}  // namespace

HalfCheetah::HalfCheetah(const Config& config)
    : HalfCheetah(config, LoadTaskModel("half_cheetah", config)) {}

HalfCheetah::HalfCheetah(const Config& config, LoadedModel model)
    : PlanarLocomotionEnv(BoxSpec("halfcheetah", 17, 6, -1, 1, 1000), config, std::move(model), 5,
                          Options()) {}

std::unique_ptr<Env> HalfCheetah::Clone() const {
  return std::make_unique<HalfCheetah>(config(), loaded_model());
}

}  // namespace apprentice::envs
