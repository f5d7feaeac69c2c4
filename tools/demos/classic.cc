#include "tools/demos/classic.h"

#include <algorithm>

namespace apprentice::demo_tools {

void CartPoleController::Act(envs::Env&, std::span<const float> obs, std::span<float> action) {
  // obs = [x, ẋ, θ, θ̇]
  const double u = 1.0 * obs[0] + 1.5 * obs[1] + 20.0 * obs[2] + 3.0 * obs[3];
  action[0] = static_cast<float>(std::clamp(u, -1.0, 1.0));
}

void MountainCarController::Act(envs::Env&, std::span<const float> obs, std::span<float> action) {
  // obs = [position, velocity]
  action[0] = obs[1] >= 0.0f ? 1.0f : -1.0f;
}

}  // namespace apprentice::demo_tools
