#include "core/envs/planar_locomotion.h"

#include <algorithm>
#include <utility>

namespace apprentice::envs {

PlanarLocomotionEnv::PlanarLocomotionEnv(EnvSpec spec, const Config& config, LoadedModel model,
                                         int default_frame_skip, PlanarLocomotionOptions options)
    : MujocoEnv(std::move(spec), config, std::move(model), default_frame_skip),
      options_(std::move(options)),
      terminate_when_unhealthy_(config.Get<bool>("terminate_when_unhealthy", true, {"end the episode when the body leaves its healthy range"})) {
  options_.ctrl_weight = config.Get<double>("ctrl_cost_weight", options_.ctrl_weight, {"weight of the control cost"});
  options_.healthy_reward = config.Get<double>("healthy_reward", options_.healthy_reward, {"reward per step while healthy"});
  const double noise_scale = config.Get<double>("reset_noise_scale", -1.0, {"scale of the initial-state noise"});
  if (noise_scale >= 0.0) options_.qpos_noise = options_.qvel_noise = noise_scale;
  int obs_dim = -options_.excluded_positions;
  for (const std::string& name : options_.joints) {
    joints_.push_back(lookup().Joint(name));
    obs_dim += joints_.back().nq + joints_.back().nv;
  }
  if (obs_dim != this->spec().obs_dim) {
    lookup().Fail("gives a " + std::to_string(obs_dim) + "-dimensional observation; expected " +
                  std::to_string(this->spec().obs_dim));
  }
}

void PlanarLocomotionEnv::ResetState(Rng& rng) {
  ResetWithNoise(rng, options_.qpos_noise, options_.qvel_noise, options_.qvel_noise_kind);
}

StepResult PlanarLocomotionEnv::Advance(std::span<const float> action) {
  const double x_before = forward_position();
  Simulate(action);
  const double x_velocity = (forward_position() - x_before) / dt();
  double ctrl = 0.0;
  for (float a : action) ctrl += static_cast<double>(a) * a;
  const bool healthy = IsHealthy();
  StepResult result;
  result.dense_reward = options_.forward_weight * x_velocity - options_.ctrl_weight * ctrl +
                        (healthy ? options_.healthy_reward : 0.0);
  result.reward = result.dense_reward;
  result.terminated = terminate_when_unhealthy_ && !healthy;
  return result;
}

void PlanarLocomotionEnv::Observe(std::span<float> obs) const {
  const mjData* d = data();
  int out = 0;
  int skip = options_.excluded_positions;
  for (const JointRef& j : joints_) {
    for (int i = 0; i < j.nq; ++i) {
      if (skip > 0) {
        --skip;
        continue;
      }
      obs[out++] = static_cast<float>(d->qpos[j.qpos + i]);
    }
  }
  const double clip = options_.velocity_clip;
  for (const JointRef& j : joints_) {
    for (int i = 0; i < j.nv; ++i) {
      const double v = d->qvel[j.dof + i];
      obs[out++] = static_cast<float>(clip > 0.0 ? std::clamp(v, -clip, clip) : v);
    }
  }
}

}  // namespace apprentice::envs
