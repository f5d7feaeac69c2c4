// Cuts each environment's stream of steps into chunks of at most T steps, in the layout of
// proto/trajectory.idl: step t's next observation is observation t+1 of the chunk, except at
// boundary steps (episode ends and the chunk's last step), whose next observations are stored
// beside them. A chunk is handed out whole, so a receiver never sees half of one.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/dds/topics.h"
#include "core/envs/env.h"

namespace apprentice::actor {

struct ChunkData {
  uint32_t env_index = 0;
  uint64_t episode_id = 0;  // episode of the chunk's first step
  uint64_t policy_version = 0;
  int obs_dim = 0, act_dim = 0;
  std::vector<float> observations, actions, rewards, dense_rewards, log_probs;
  std::vector<uint8_t> flags;
  std::vector<uint32_t> boundary_steps;
  std::vector<float> boundary_next_observations;
  int steps() const { return static_cast<int>(rewards.size()); }
};

// Not thread-safe. Buffers are reserved once; Record allocates nothing.
class ChunkAssembler {
 public:
  ChunkAssembler(int num_envs, int obs_dim, int act_dim, int chunk_length, bool with_log_probs);

  // One step of env: the observation it acted on, its action (and log-prob), what happened,
  // and the observation after it (the final one when the episode ended). first: the step
  // started an episode.
  void Record(int env, std::span<const float> obs, std::span<const float> action, float log_prob,
              const envs::StepResult& result, bool first, std::span<const float> next_obs);
  bool Full(int env) const { return chunks_[env].steps() >= chunk_length_; }
  bool Empty(int env) const { return chunks_[env].steps() == 0; }
  // The env's chunk so far, its last step made a boundary; the env's buffer starts afresh.
  ChunkData& Finish(int env, uint64_t policy_version);
  // After Finish: clears the env's buffer for the next chunk.
  void Restart(int env);

 private:
  int obs_dim_, act_dim_, chunk_length_;
  bool with_log_probs_;
  std::vector<ChunkData> chunks_;
  std::vector<std::vector<float>> last_next_obs_;
  std::vector<uint64_t> episodes_;  // current episode of each env
};

// Points msg's sequences at data (no copy): data must outlive the write of msg.
void FillChunkMessage(ChunkData& data, dds::TrajectoryChunk& msg);

}  // namespace apprentice::actor
