// In-memory view of one trajectory chunk as the actors publish it (proto/trajectory.idl,
// apprentice_msg_TrajectoryChunk), independent of DDS so the replay tables, the on-policy
// rollouts and their tests need no middleware. Spans point into the received sample (or the
// producer's own buffers); nothing is copied until a consumer stores it.
#pragma once

#include <cstdint>
#include <span>
#include <string_view>

#include "core/replay/step_flags.h"

namespace apprentice::replay {

// Step t: observations[t*obs_dim ..], actions[t*act_dim ..], rewards[t], dense_rewards[t],
// behaviour_log_probs[t] (or empty), step_flags[t] (step_flags.h). Its next observation is step
// t+1's observation unless t is in boundary_steps (every terminated/truncated step and always
// the last), whose next observations are boundary_next_observations in the same order.
struct ChunkView {
  std::string_view sender_id;  // with env_index: which environment stream the chunk continues
  uint32_t env_index = 0;
  uint64_t episode_id = 0;
  uint64_t policy_version = 0;
  uint32_t obs_dim = 0;
  uint32_t act_dim = 0;
  uint32_t num_steps = 0;
  bool evaluation = false;
  std::span<const float> observations;
  std::span<const float> actions;
  std::span<const float> rewards;
  std::span<const float> dense_rewards;
  std::span<const float> behaviour_log_probs;
  std::span<const uint8_t> step_flags;
  std::span<const uint32_t> boundary_steps;
  std::span<const float> boundary_next_observations;
};

}  // namespace apprentice::replay
