// The synthetic trajectories of the end-to-end replay tests: the fake actor publishes them, the
// fake learner checks every sampled sequence against them. Every value encodes where it came
// from, so a wrong row, a sequence that crosses an episode end, or a mixed-up key shows.
//
// Stream (actor a, env e), global step g (0-based within the stream):
//   observation  [a·100 + e, g, g + 2, g + 3, ...]            (obs_dim ≥ 2)
//   final obs    [a·100 + e, −(g + 1), ...] at an episode end (the boundary next observation)
//   action       [g + 0.5, g + 1.5, ...]   reward g/4   dense reward −g
//   episodes     of kEpisodeLength steps; episode k ends terminated unless k % 3 == 2 (truncated)
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/replay/chunk_view.h"
#include "proto/trajectory.h"
#include "tests/replay/test_util.h"

namespace apprentice::replay::fake {

inline constexpr uint64_t kEpisodeLength = 37;

inline float StreamTag(uint32_t actor, uint32_t env) {
  return static_cast<float>(actor * 100 + env);
}

inline void Observation(uint32_t actor, uint32_t env, uint64_t g, uint32_t obs_dim, float* out) {
  out[0] = StreamTag(actor, env);
  out[1] = static_cast<float>(g);
  for (uint32_t j = 2; j < obs_dim; ++j) out[j] = static_cast<float>(g + j);
}

inline void FinalObservation(uint32_t actor, uint32_t env, uint64_t g, uint32_t obs_dim,
                             float* out) {
  Observation(actor, env, g + 1, obs_dim, out);
  out[1] = -static_cast<float>(g + 1);
}

inline bool EndsEpisode(uint64_t g) { return (g + 1) % kEpisodeLength == 0; }
inline uint8_t EndFlag(uint64_t g) {
  return ((g + 1) / kEpisodeLength - 1) % 3 == 2 ? step_flags::kTruncated : step_flags::kTerminated;
}
inline uint8_t Flags(uint64_t g) {
  uint8_t f = g % kEpisodeLength == 0 ? step_flags::kFirst : 0;
  if (EndsEpisode(g)) f |= EndFlag(g);
  return f;
}

// Steps g0 .. g0 + steps − 1 of stream (actor, env).
inline testing::OwnedChunk StreamChunk(uint32_t actor, uint32_t env, uint64_t g0, uint32_t steps,
                                       uint32_t obs_dim, uint32_t act_dim) {
  testing::OwnedChunk c;
  c.env_index = env;
  c.episode_id = g0 / kEpisodeLength;
  c.obs_dim = obs_dim;
  c.act_dim = act_dim;
  std::vector<float> row(obs_dim);
  for (uint32_t t = 0; t < steps; ++t) {
    const uint64_t g = g0 + t;
    Observation(actor, env, g, obs_dim, row.data());
    c.observations.insert(c.observations.end(), row.begin(), row.end());
    for (uint32_t k = 0; k < act_dim; ++k) c.actions.push_back(static_cast<float>(g) + 0.5f + k);
    c.rewards.push_back(static_cast<float>(g) / 4.0f);
    c.dense_rewards.push_back(-static_cast<float>(g));
    c.flags.push_back(Flags(g));
    if (EndsEpisode(g) || t + 1 == steps) {
      c.boundary_steps.push_back(t);
      if (EndsEpisode(g)) {
        FinalObservation(actor, env, g, obs_dim, row.data());
      } else {
        Observation(actor, env, g + 1, obs_dim, row.data());
      }
      c.boundary_next_observations.insert(c.boundary_next_observations.end(), row.begin(),
                                          row.end());
    }
  }
  return c;
}

// Points msg's sequences at c's arrays (c must outlive the write).
inline void Fill(testing::OwnedChunk& c, apprentice_msg_TrajectoryChunk& msg) {
  msg.obs_dim = c.obs_dim;
  msg.act_dim = c.act_dim;
  msg.num_steps = c.num_steps();
  msg.env_index = c.env_index;
  msg.episode_id = c.episode_id;
  msg.policy_version = c.policy_version;
  msg.evaluation = c.evaluation;
  auto borrow = [](auto& seq, auto& v) {
    seq._buffer = v.data();
    seq._length = static_cast<uint32_t>(v.size());
    seq._maximum = seq._length;
    seq._release = false;
  };
  borrow(msg.observations, c.observations);
  borrow(msg.actions, c.actions);
  borrow(msg.rewards, c.rewards);
  borrow(msg.dense_rewards, c.dense_rewards);
  borrow(msg.step_flags, c.flags);
  borrow(msg.boundary_steps, c.boundary_steps);
  borrow(msg.boundary_next_observations, c.boundary_next_observations);
  msg.behaviour_log_probs._buffer = nullptr;
  msg.behaviour_log_probs._length = msg.behaviour_log_probs._maximum = 0;
  msg.behaviour_log_probs._release = false;
}

}  // namespace apprentice::replay::fake
