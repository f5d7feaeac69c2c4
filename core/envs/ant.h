// Ant (Gymnasium v5): obs 105 = qpos without the torso x, y (13) + qvel (14) + contact forces
// cfrc_ext clipped to ±1 for the 13 bodies after the world (78); act 8 in [-1, 1]; reward
// Δx_torso/dt + 1 (healthy) − 0.5‖a‖² − 5e-4‖clip(cfrc_ext)‖²; terminates when not healthy:
// torso z ∉ [0.2, 1.0] or the state is not finite. Reset qpos0 + U(±0.1), qvel 0.1·N(0, 1).
// Needs joints root (free), hip_1..4, ankle_1..4 and body torso.
#pragma once

#include <memory>
#include <vector>

#include "core/common/config.h"
#include "core/envs/mujoco_env.h"

namespace apprentice::envs {

class Ant final : public MujocoEnv {
 public:
  explicit Ant(const Config& config = Config());
  Ant(const Config& config, LoadedModel model);
  std::unique_ptr<Env> Clone() const override;
  double torso_x() const { return data()->xpos[3 * torso_]; }

 private:
  void ResetState(Rng& rng) override;
  StepResult Advance(std::span<const float> action) override;
  void Observe(std::span<float> obs) const override;
  bool IsHealthy() const;

  std::vector<JointRef> joints_;  // root first
  int torso_;
  double ctrl_weight_;
  double contact_weight_;
  double healthy_reward_;
  double noise_;
  bool terminate_when_unhealthy_;
};

}  // namespace apprentice::envs
