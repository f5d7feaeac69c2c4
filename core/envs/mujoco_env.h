// The base of every MuJoCo task: one shared read-only model, one mjData of its own, frame-skipped
// stepping with the action written to ctrl, and Gymnasium's reset-noise conventions.
#pragma once

#include <mujoco/mujoco.h>

#include <span>
#include <string>

#include "core/common/config.h"
#include "core/envs/episodic_env.h"
#include "core/envs/mujoco_model.h"

namespace apprentice::envs {

// Invariant: data() always belongs to model(); after Reset() or SetState() the derived
// quantities (xpos, site poses, ...) are consistent with qpos/qvel (mj_forward has run), and
// after a Step() they are those mj_step left (positions of the new state, as Gymnasium reads).
// Stepping allocates nothing.
class MujocoEnv : public EpisodicEnv {
 public:
  enum class Noise { kUniform, kNormal };
  const mjModel* model() const { return model_.model.get(); }
  mjData* data() { return data_.get(); }
  const mjData* data() const { return data_.get(); }
  const std::string& model_label() const { return model_.label; }
  int frame_skip() const { return frame_skip_; }
  // Seconds of simulated time per Step(): frame_skip × timestep.
  double dt() const { return frame_skip_ * model()->opt.timestep; }
  // Sets qpos (nq) and qvel (nv) and runs mj_forward, like Gymnasium's set_state. For tests,
  // demonstrators and replaying saved states.
  void SetState(std::span<const double> qpos, std::span<const double> qvel);

 protected:
  // config may set frame_skip; everything else the task reads itself.
  MujocoEnv(EnvSpec spec, const Config& config, LoadedModel model, int default_frame_skip);

  // Writes action to ctrl (MuJoCo clamps it to ctrlrange) and steps frame_skip times. With
  // post_constraint set it also computes cfrc_ext / cacc (mj_rnePostConstraint), which tasks
  // with contact-force terms need.
  void Simulate(std::span<const float> action, bool post_constraint = false);
  // frame_skip × mj_step with ctrl as it is (for tasks that compute ctrl themselves).
  void StepPhysics(bool post_constraint = false);
  // qpos = qpos0 + U(-qpos_scale, qpos_scale); qvel = 0 + noise of qvel_scale (uniform range or
  // normal σ); then mj_forward.
  void ResetWithNoise(Rng& rng, double qpos_scale, double qvel_scale, Noise qvel_noise);

  const ModelLookup& lookup() const { return lookup_; }
  const LoadedModel& loaded_model() const { return model_; }
  const Config& config() const { return config_; }

 private:
  LoadedModel model_;
  UniqueMjData data_;
  ModelLookup lookup_;
  Config config_;
  int frame_skip_;
};

}  // namespace apprentice::envs
