#include "core/envs/ant.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace apprentice::envs {
namespace {

constexpr const char* kJoints[] = {"root",  "hip_1",   "ankle_1", "hip_2",  "ankle_2",
                                   "hip_3", "ankle_3", "hip_4",   "ankle_4"};
constexpr int kBodies = 13;  // cfrc_ext rows observed: bodies 1..13

}  // namespace

Ant::Ant(const Config& config) : Ant(config, LoadTaskModel("ant", config)) {}

Ant::Ant(const Config& config, LoadedModel model)
    : MujocoEnv(BoxSpec("ant", 105, 8, -1, 1, 1000), config, std::move(model), 5),
      torso_(lookup().Body("torso")),
      ctrl_weight_(config.Get<double>("ctrl_cost_weight", 0.5, {"weight of the control cost"})),
      contact_weight_(config.Get<double>("contact_cost_weight", 5e-4, {"weight of the contact cost"})),
      healthy_reward_(config.Get<double>("healthy_reward", 1.0, {"reward per step while healthy"})),
      noise_(config.Get<double>("reset_noise_scale", 0.1, {"scale of the initial-state noise"})),
      terminate_when_unhealthy_(config.Get<bool>("terminate_when_unhealthy", true, {"end the episode when the body leaves its healthy range"})) {
  for (const char* name : kJoints) joints_.push_back(lookup().Joint(name));
  if (this->model()->nbody != kBodies + 1) {
    lookup().Fail("has " + std::to_string(this->model()->nbody - 1) +
                  " bodies besides the world; the contact observation needs 13");
  }
}

std::unique_ptr<Env> Ant::Clone() const { return std::make_unique<Ant>(config(), loaded_model()); }

void Ant::ResetState(Rng& rng) { ResetWithNoise(rng, noise_, noise_, Noise::kNormal); }

bool Ant::IsHealthy() const {
  const mjData* d = data();
  for (int i = 0; i < model()->nq; ++i) {
    if (!std::isfinite(d->qpos[i])) return false;
  }
  for (int i = 0; i < model()->nv; ++i) {
    if (!std::isfinite(d->qvel[i])) return false;
  }
  const double z = d->qpos[joints_[0].qpos + 2];
  return z >= 0.2 && z <= 1.0;
}

StepResult Ant::Advance(std::span<const float> action) {
  const double x_before = torso_x();
  Simulate(action, /*post_constraint=*/true);
  const double x_velocity = (torso_x() - x_before) / dt();
  double ctrl = 0.0;
  for (float a : action) ctrl += static_cast<double>(a) * a;
  double contact = 0.0;
  const mjData* d = data();
  for (int i = 6; i < 6 * (kBodies + 1); ++i) {
    const double f = std::clamp(d->cfrc_ext[i], -1.0, 1.0);
    contact += f * f;
  }
  const bool healthy = IsHealthy();
  StepResult result;
  result.terminated = terminate_when_unhealthy_ && !healthy;
  result.dense_reward = x_velocity + (healthy ? healthy_reward_ : 0.0) - ctrl_weight_ * ctrl -
                        contact_weight_ * contact;
  result.reward = result.dense_reward;
  return result;
}

void Ant::Observe(std::span<float> obs) const {
  const mjData* d = data();
  int out = 0;
  for (size_t j = 0; j < joints_.size(); ++j) {
    for (int i = (j == 0 ? 2 : 0); i < joints_[j].nq; ++i) {
      obs[out++] = static_cast<float>(d->qpos[joints_[j].qpos + i]);
    }
  }
  for (const JointRef& j : joints_) {
    for (int i = 0; i < j.nv; ++i) obs[out++] = static_cast<float>(d->qvel[j.dof + i]);
  }
  for (int i = 6; i < 6 * (kBodies + 1); ++i) {
    obs[out++] = static_cast<float>(std::clamp(d->cfrc_ext[i], -1.0, 1.0));
  }
}

}  // namespace apprentice::envs
