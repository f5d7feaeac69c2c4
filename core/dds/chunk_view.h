// The DDS-free view (core/replay/chunk_view.h) of a received TrajectoryChunk: spans into the
// sample (or its loan), so it lives no longer than the sample.
#pragma once

#include "core/dds/sequence.h"
#include "core/dds/topics.h"
#include "core/replay/chunk_view.h"

namespace apprentice::dds {

inline replay::ChunkView ViewOf(const TrajectoryChunk& s) {
  replay::ChunkView v;
  v.sender_id = GetString(s.header.sender_id);
  v.env_index = s.env_index;
  v.episode_id = s.episode_id;
  v.policy_version = s.policy_version;
  v.obs_dim = s.obs_dim;
  v.act_dim = s.act_dim;
  v.num_steps = s.num_steps;
  v.evaluation = s.evaluation;
  v.observations = View(s.observations);
  v.actions = View(s.actions);
  v.rewards = View(s.rewards);
  v.dense_rewards = View(s.dense_rewards);
  v.behaviour_log_probs = View(s.behaviour_log_probs);
  v.step_flags = View(s.step_flags);
  v.boundary_steps = View(s.boundary_steps);
  v.boundary_next_observations = View(s.boundary_next_observations);
  return v;
}

}  // namespace apprentice::dds
