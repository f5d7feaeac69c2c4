// In-memory view of one trajectory chunk as the actors publish it (proto/trajectory.idl,
// apprentice_msg_TrajectoryChunk), independent of DDS so the tables and their tests need no
// middleware. Spans point into the received sample; nothing is copied until a table stores it.
#pragma once

#include <cstdint>
#include <span>
#include <string_view>

namespace apprentice::replay {

// Step flags. The low three bits are the wire flags of trajectory.idl; the others are the
// storage's own and never leave the server.
namespace step_flags {
inline constexpr uint8_t kFirst = 1;       // first step of an episode
inline constexpr uint8_t kTerminated = 2;  // no bootstrap after this step
inline constexpr uint8_t kTruncated = 4;   // cut by a time limit: bootstrap from next obs
inline constexpr uint8_t kWireMask = 7;
inline constexpr uint8_t kBoundary = 8;     // storage holds this step's next observation
inline constexpr uint8_t kDemo = 16;        // a demonstration step
inline constexpr uint8_t kHasLogProb = 32;  // behaviour_log_prob is meaningful
inline constexpr uint8_t kEnd = kTerminated | kTruncated;
}  // namespace step_flags

// Step t: observations[t*obs_dim ..], actions[t*act_dim ..], rewards[t], dense_rewards[t],
// behaviour_log_probs[t] (or empty), step_flags[t]. Its next observation is step t+1's
// observation unless t is in boundary_steps (every terminated/truncated step and always the
// last), whose next observations are boundary_next_observations in the same order.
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
