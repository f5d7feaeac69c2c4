// Factories for replay tests (Reverb's MakeTable/MakeItem habit): owned chunks whose values
// encode their position, so a test can tell which step it got back.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/demos/dataset.h"
#include "core/replay/chunk_view.h"

namespace apprentice::replay::testing {

// Owns the arrays a ChunkView points into.
struct OwnedChunk {
  std::string sender = "actor-0";
  uint32_t env_index = 0;
  uint64_t episode_id = 0;
  uint64_t policy_version = 0;
  uint32_t obs_dim = 0, act_dim = 0;
  bool evaluation = false;
  std::vector<float> observations, actions, rewards, dense_rewards, log_probs;
  std::vector<uint8_t> flags;
  std::vector<uint32_t> boundary_steps;
  std::vector<float> boundary_next_observations;

  uint32_t num_steps() const { return static_cast<uint32_t>(rewards.size()); }
  ChunkView view() const {
    ChunkView v;
    v.sender_id = sender;
    v.env_index = env_index;
    v.episode_id = episode_id;
    v.policy_version = policy_version;
    v.obs_dim = obs_dim;
    v.act_dim = act_dim;
    v.num_steps = num_steps();
    v.evaluation = evaluation;
    v.observations = observations;
    v.actions = actions;
    v.rewards = rewards;
    v.dense_rewards = dense_rewards;
    v.behaviour_log_probs = log_probs;
    v.step_flags = flags;
    v.boundary_steps = boundary_steps;
    v.boundary_next_observations = boundary_next_observations;
    return v;
  }
};

// A chunk of `steps` steps of one environment whose observation after global step g is
// {g, g, ...} (obs row t = start + t), action {g + 0.5}, reward g. `ends` maps a step index in
// the chunk to its end flag (kTerminated or kTruncated); the step after an end is kFirst.
// first: whether step 0 starts an episode.
inline OwnedChunk MakeChunk(uint32_t obs_dim, uint32_t act_dim, uint32_t steps, float start,
                            bool first = true, std::vector<std::pair<uint32_t, uint8_t>> ends = {},
                            uint64_t policy_version = 0) {
  OwnedChunk c;
  c.obs_dim = obs_dim;
  c.act_dim = act_dim;
  c.policy_version = policy_version;
  bool next_is_first = first;
  for (uint32_t t = 0; t < steps; ++t) {
    const float g = start + static_cast<float>(t);
    for (uint32_t j = 0; j < obs_dim; ++j) c.observations.push_back(g);
    for (uint32_t j = 0; j < act_dim; ++j) c.actions.push_back(g + 0.5f);
    c.rewards.push_back(g);
    c.dense_rewards.push_back(-g);
    uint8_t f = next_is_first ? step_flags::kFirst : 0;
    next_is_first = false;
    for (const auto& [at, end] : ends) {
      if (at == t) {
        f |= end;
        next_is_first = true;
      }
    }
    c.flags.push_back(f);
    if ((f & step_flags::kEnd) || t + 1 == steps) {
      c.boundary_steps.push_back(t);
      // Final observation of the step: g + 1 (the reset observation is the next row's g + 1
      // too in this synthetic data, which is fine: the tests check which row is read).
      for (uint32_t j = 0; j < obs_dim; ++j) c.boundary_next_observations.push_back(g + 1.0f);
    }
  }
  return c;
}

// Demo dataset: `episodes` episodes of `length` rows; observation row value 1000 + row,
// next observation 1000 + row + 1; terminated episodes when `terminated`, else timeouts.
inline demos::DemoDataset MakeDemos(uint32_t obs_dim, uint32_t act_dim, int episodes, int length,
                                    bool terminated = true) {
  demos::DemoDataset d;
  d.obs_dim = static_cast<int>(obs_dim);
  d.act_dim = static_cast<int>(act_dim);
  d.task = "Test";
  int row = 0;
  for (int e = 0; e < episodes; ++e) {
    for (int t = 0; t < length; ++t, ++row) {
      for (uint32_t j = 0; j < obs_dim; ++j) {
        d.observations.push_back(1000.0f + row);
        d.next_observations.push_back(1000.0f + row + 1);
      }
      for (uint32_t j = 0; j < act_dim; ++j) d.actions.push_back(0.25f);
      d.rewards.push_back(t + 1 == length ? 1.0f : 0.0f);
      const bool last = t + 1 == length;
      d.terminals.push_back(last && terminated ? 1 : 0);
      d.timeouts.push_back(last && !terminated ? 1 : 0);
    }
  }
  return d;
}

}  // namespace apprentice::replay::testing
