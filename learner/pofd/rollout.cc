#include "learner/pofd/rollout.h"

#include <algorithm>

#include "core/common/error.h"

namespace apprentice::learner::pofd {

void RolloutBatch::Clear() {
  obs_.clear();
  act_.clear();
  rewards_.clear();
  train_rewards_.clear();
  dense_.clear();
  logp_.clear();
  boot_obs_.clear();
  flags_.clear();
  versions_.clear();
  boot_index_.clear();
  next_.clear();
  open_.clear();
  chunks_ = links_ = 0;
}

void RolloutBatch::Append(const replay::ChunkView& c) {
  const size_t t = c.num_steps, n = static_cast<size_t>(obs_dim_),
               m = static_cast<size_t>(act_dim_);
  if (t == 0 || c.observations.size() != t * n || c.actions.size() != t * m ||
      c.rewards.size() != t || c.step_flags.size() != t || c.behaviour_log_probs.size() != t ||
      (!c.dense_rewards.empty() && c.dense_rewards.size() != t) ||
      c.boundary_next_observations.size() != c.boundary_steps.size() * n ||
      c.boundary_steps.empty() || c.boundary_steps.back() != c.num_steps - 1)
    throw Error(ErrorCode::kInvalidArgument, "RolloutBatch::Append: inconsistent chunk");
  const int64_t base = static_cast<int64_t>(size());
  // Link to the open end of the same stream and env if this chunk carries on that episode.
  const auto key = std::make_pair(std::string(c.sender_id), c.env_index);
  auto it = open_.find(key);
  if (it != open_.end()) {
    const auto [episode, last] = it->second;
    const int64_t b = boot_index_[static_cast<size_t>(last)];
    const bool same_state = b >= 0 && std::equal(c.observations.begin(), c.observations.begin() + n,
                                                 boot_obs_.begin() + b * static_cast<int64_t>(n));
    if (episode == c.episode_id && same_state &&
        (c.step_flags[0] & replay::step_flags::kFirst) == 0) {
      next_[static_cast<size_t>(last)] = base;
      ++links_;
    }
    open_.erase(it);
  }
  obs_.insert(obs_.end(), c.observations.begin(), c.observations.end());
  act_.insert(act_.end(), c.actions.begin(), c.actions.end());
  rewards_.insert(rewards_.end(), c.rewards.begin(), c.rewards.end());
  train_rewards_.insert(train_rewards_.end(), c.rewards.begin(), c.rewards.end());
  if (c.dense_rewards.empty()) {
    dense_.insert(dense_.end(), t, 0.0f);
  } else {
    dense_.insert(dense_.end(), c.dense_rewards.begin(), c.dense_rewards.end());
  }
  logp_.insert(logp_.end(), c.behaviour_log_probs.begin(), c.behaviour_log_probs.end());
  flags_.insert(flags_.end(), c.step_flags.begin(), c.step_flags.end());
  versions_.insert(versions_.end(), t, c.policy_version);
  const size_t first_boot = boot_obs_.size() / std::max<size_t>(n, 1);
  boot_obs_.insert(boot_obs_.end(), c.boundary_next_observations.begin(),
                   c.boundary_next_observations.end());
  boot_index_.insert(boot_index_.end(), t, -1);
  next_.resize(next_.size() + t);
  size_t k = 0;
  for (size_t i = 0; i < t; ++i) {
    const size_t idx = static_cast<size_t>(base) + i;
    const bool boundary = k < c.boundary_steps.size() && c.boundary_steps[k] == i;
    if (boundary) boot_index_[idx] = static_cast<int64_t>(first_boot + k++);
    const bool ends = (c.step_flags[i] & replay::step_flags::kEnd) != 0;
    // Inside a chunk the next step continues the trajectory unless the episode ended here.
    next_[idx] = (!ends && i + 1 < t) ? static_cast<int64_t>(idx + 1) : -1;
  }
  if (k != c.boundary_steps.size())
    throw Error(ErrorCode::kInvalidArgument, "RolloutBatch::Append: boundary steps out of order");
  if ((c.step_flags[t - 1] & replay::step_flags::kEnd) == 0)
    open_[key] = {c.episode_id, base + static_cast<int64_t>(t) - 1};
  ++chunks_;
}

void ComputeGae(const RolloutBatch& batch, std::span<const float> rewards,
                std::span<const float> values, std::span<const float> bootstrap_values, float gamma,
                float lambda, std::vector<float>& advantages, std::vector<float>& returns) {
  const size_t n = batch.size();
  if (rewards.size() != n || values.size() != n ||
      bootstrap_values.size() != static_cast<size_t>(batch.bootstrap_obs().cols()))
    throw Error(ErrorCode::kInvalidArgument, "ComputeGae: lengths do not match the batch");
  advantages.assign(n, 0.0f);
  returns.assign(n, 0.0f);
  const auto flags = batch.flags();
  const auto boot = batch.bootstrap_index();
  const auto next = batch.continuation();
  // Continuations always point forward, so one backward pass sees every A_{next} first.
  for (size_t i = n; i-- > 0;) {
    const bool terminated = (flags[i] & replay::step_flags::kTerminated) != 0;
    float next_value = 0.0f;
    if (!terminated)
      next_value = boot[i] >= 0 ? bootstrap_values[static_cast<size_t>(boot[i])] : values[i + 1];
    const float delta = rewards[i] + gamma * next_value - values[i];
    const float carried = next[i] >= 0 ? advantages[static_cast<size_t>(next[i])] : 0.0f;
    advantages[i] = delta + gamma * lambda * carried;
    returns[i] = advantages[i] + values[i];
  }
}

}  // namespace apprentice::learner::pofd
