// The one list of tasks by name. Tasks() is the whole registry: adding a task means adding a row
// there (no static-initialiser registration). A task is made from its name and a config section
// holding its overrides:
//   model_path         an MJCF file replacing the embedded model (MuJoCo tasks)
//   max_episode_steps  the truncation limit
//   frame_skip, reset_noise_scale, ctrl_cost_weight, healthy_reward, terminate_when_unhealthy
//                      (where the task has them)
//   sparse_k           TYPE3 mark spacing          sparse_threshold  TYPE1 / TYPE4 threshold
//   sparse_steps       TYPE1 / TYPE2 consecutive steps
//   success_tolerance, shaped                      insertion tasks
#pragma once

#include <memory>
#include <span>
#include <string_view>

#include "core/common/config.h"
#include "core/envs/env.h"

namespace apprentice::envs {

struct TaskEntry {
  std::string_view name;
  std::string_view description;
  std::unique_ptr<Env> (*make)(const Config& config);
};

// Every task, in a stable order.
std::span<const TaskEntry> Tasks();

// Throws Error(kConfig) naming the unknown task and listing the known ones.
std::unique_ptr<Env> MakeEnv(std::string_view name, const Config& config = Config());

}  // namespace apprentice::envs
