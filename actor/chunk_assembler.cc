#include "actor/chunk_assembler.h"

#include "core/dds/sequence.h"

namespace apprentice::actor {

ChunkAssembler::ChunkAssembler(int num_envs, int obs_dim, int act_dim, int chunk_length, bool with_log_probs)
    : obs_dim_(obs_dim), act_dim_(act_dim), chunk_length_(chunk_length), with_log_probs_(with_log_probs),
      chunks_(num_envs), last_next_obs_(num_envs, std::vector<float>(obs_dim)), episodes_(num_envs, 0) {
  for (int e = 0; e < num_envs; ++e) {
    auto& c = chunks_[e];
    c.env_index = e;
    c.obs_dim = obs_dim;
    c.act_dim = act_dim;
    c.observations.reserve(size_t(chunk_length) * obs_dim);
    c.actions.reserve(size_t(chunk_length) * act_dim);
    c.rewards.reserve(chunk_length);
    c.dense_rewards.reserve(chunk_length);
    c.flags.reserve(chunk_length);
    if (with_log_probs) c.log_probs.reserve(chunk_length);
  }
}

void ChunkAssembler::Record(int env, std::span<const float> obs, std::span<const float> action, float log_prob,
                            const envs::StepResult& result, bool first, std::span<const float> next_obs) {
  ChunkData& c = chunks_[env];
  if (c.steps() == 0) c.episode_id = episodes_[env];
  c.observations.insert(c.observations.end(), obs.begin(), obs.end());
  c.actions.insert(c.actions.end(), action.begin(), action.end());
  c.rewards.push_back(static_cast<float>(result.reward));
  c.dense_rewards.push_back(static_cast<float>(result.dense_reward));
  if (with_log_probs_) c.log_probs.push_back(log_prob);
  uint8_t flags = first ? apprentice_msg_kStepFirst : 0;
  if (result.terminated) flags |= apprentice_msg_kStepTerminated;
  if (result.truncated) flags |= apprentice_msg_kStepTruncated;
  c.flags.push_back(flags);
  if (result.terminated || result.truncated) {
    c.boundary_steps.push_back(static_cast<uint32_t>(c.steps() - 1));
    c.boundary_next_observations.insert(c.boundary_next_observations.end(), next_obs.begin(), next_obs.end());
    ++episodes_[env];
  }
  std::copy(next_obs.begin(), next_obs.end(), last_next_obs_[env].begin());
}

ChunkData& ChunkAssembler::Finish(int env, uint64_t policy_version) {
  ChunkData& c = chunks_[env];
  c.policy_version = policy_version;
  const uint32_t last = static_cast<uint32_t>(c.steps() - 1);
  if (c.boundary_steps.empty() || c.boundary_steps.back() != last) {
    c.boundary_steps.push_back(last);
    const auto& next = last_next_obs_[env];
    c.boundary_next_observations.insert(c.boundary_next_observations.end(), next.begin(), next.end());
  }
  return c;
}

void ChunkAssembler::Restart(int env) {
  ChunkData& c = chunks_[env];
  c.observations.clear();
  c.actions.clear();
  c.rewards.clear();
  c.dense_rewards.clear();
  c.log_probs.clear();
  c.flags.clear();
  c.boundary_steps.clear();
  c.boundary_next_observations.clear();
}

void FillChunkMessage(ChunkData& data, dds::TrajectoryChunk& msg) {
  msg.policy_version = data.policy_version;
  msg.env_index = data.env_index;
  msg.episode_id = data.episode_id;
  msg.obs_dim = static_cast<uint32_t>(data.obs_dim);
  msg.act_dim = static_cast<uint32_t>(data.act_dim);
  msg.num_steps = static_cast<uint32_t>(data.steps());
  dds::Borrow(msg.observations, data.observations);
  dds::Borrow(msg.actions, data.actions);
  dds::Borrow(msg.rewards, data.rewards);
  dds::Borrow(msg.dense_rewards, data.dense_rewards);
  dds::Borrow(msg.behaviour_log_probs, data.log_probs);
  dds::Borrow(msg.step_flags, data.flags);
  dds::Borrow(msg.boundary_steps, data.boundary_steps);
  dds::Borrow(msg.boundary_next_observations, data.boundary_next_observations);
}

}  // namespace apprentice::actor
