#include "core/envs/mujoco_env.h"

#include <algorithm>
#include <utility>

#include "core/common/error.h"

namespace apprentice::envs {

MujocoEnv::MujocoEnv(EnvSpec spec, const Config& config, LoadedModel model, int default_frame_skip)
    : EpisodicEnv(spec, config),
      model_(std::move(model)),
      data_(mj_makeData(model_.model.get())),
      lookup_(model_.model.get(), spec.name, model_.label),
      config_(config),
      frame_skip_(config.Get<int>("frame_skip", default_frame_skip, {"physics steps per env step", 1})) {
  if (data_ == nullptr) throw Error(ErrorCode::kModel, spec.name + ": mj_makeData failed");
  if (frame_skip_ <= 0) {
    throw Error(ErrorCode::kConfig,
                config.source() + ": " + spec.name + ": frame_skip must be positive");
  }
  lookup_.RequireActuators(spec.act_dim);
  // Gymnasium takes the action box from the actuators' control ranges.
  const mjModel* m = model_.model.get();
  for (int i = 0; i < m->nu; ++i) {
    if (m->actuator_ctrllimited[i]) {
      mutable_spec().act_low[i] = static_cast<float>(m->actuator_ctrlrange[2 * i]);
      mutable_spec().act_high[i] = static_cast<float>(m->actuator_ctrlrange[2 * i + 1]);
    }
  }
}

void MujocoEnv::SetState(std::span<const double> qpos, std::span<const double> qvel) {
  const mjModel* m = model();
  if (qpos.size() != static_cast<size_t>(m->nq) || qvel.size() != static_cast<size_t>(m->nv)) {
    throw Error(ErrorCode::kInvalidArgument, spec().name +
                                                 ": SetState needs nq=" + std::to_string(m->nq) +
                                                 ", nv=" + std::to_string(m->nv));
  }
  std::copy(qpos.begin(), qpos.end(), data_->qpos);
  std::copy(qvel.begin(), qvel.end(), data_->qvel);
  mj_forward(m, data_.get());
}

void MujocoEnv::Simulate(std::span<const float> action, bool post_constraint) {
  const mjModel* m = model();
  mjData* d = data_.get();
  for (int i = 0; i < m->nu; ++i) d->ctrl[i] = action[i];
  StepPhysics(post_constraint);
}

void MujocoEnv::StepPhysics(bool post_constraint) {
  const mjModel* m = model();
  mjData* d = data_.get();
  for (int i = 0; i < frame_skip_; ++i) mj_step(m, d);
  if (post_constraint) mj_rnePostConstraint(m, d);
}

void MujocoEnv::ResetWithNoise(Rng& rng, double qpos_scale, double qvel_scale, Noise qvel_noise) {
  const mjModel* m = model();
  mjData* d = data_.get();
  mj_resetData(m, d);
  for (int i = 0; i < m->nq; ++i) d->qpos[i] = m->qpos0[i] + rng.Uniform(-qpos_scale, qpos_scale);
  for (int i = 0; i < m->nv; ++i) {
    d->qvel[i] = qvel_noise == Noise::kUniform ? rng.Uniform(-qvel_scale, qvel_scale)
                                               : qvel_scale * rng.Normal();
  }
  mj_forward(m, d);
}

}  // namespace apprentice::envs
