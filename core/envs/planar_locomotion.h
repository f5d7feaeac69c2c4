// Hopper, Walker2d, HalfCheetah and Swimmer share one shape (Gymnasium v5): the observation is
// the named joints' positions without the leading forward coordinate(s) followed by their
// velocities; the reward is forward_weight·Δx/dt + healthy_reward − ctrl_weight·‖a‖².
#pragma once

#include <span>
#include <string>
#include <vector>

#include "core/envs/mujoco_env.h"

namespace apprentice::envs {

struct PlanarLocomotionOptions {
  // Joints in observation order; joints[0] is the forward slide whose position is x.
  std::vector<std::string> joints;
  int excluded_positions = 1;  // leading position coordinates left out of the observation
  double forward_weight = 1.0;
  double ctrl_weight = 1e-3;
  double healthy_reward = 0.0;  // paid on every healthy step
  double velocity_clip = 0.0;   // 0: velocities unclipped
  double qpos_noise = 0.0;      // uniform half-width
  double qvel_noise = 0.0;
  MujocoEnv::Noise qvel_noise_kind = MujocoEnv::Noise::kUniform;
};

// Invariant: obs_dim == Σ joint nq − excluded_positions + Σ joint nv, fixed at construction
// (checked against the spec). Termination happens only through IsHealthy().
class PlanarLocomotionEnv : public MujocoEnv {
 public:
  // Position of the forward slide (the torso's x): what TYPE3 sparse rewards count.
  double forward_position() const { return data()->qpos[joints_[0].qpos]; }

 protected:
  PlanarLocomotionEnv(EnvSpec spec, const Config& config, LoadedModel model, int default_frame_skip,
                      PlanarLocomotionOptions options);
  virtual bool IsHealthy() const { return true; }
  double qpos_of(int joint_index) const { return data()->qpos[joints_[joint_index].qpos]; }
  const std::vector<JointRef>& joints() const { return joints_; }

  void ResetState(Rng& rng) override;
  StepResult Advance(std::span<const float> action) override;
  void Observe(std::span<float> obs) const override;

 private:
  PlanarLocomotionOptions options_;
  std::vector<JointRef> joints_;
  bool terminate_when_unhealthy_;
};

}  // namespace apprentice::envs
