// An on-policy batch: consecutive steps of the behaviour policy, appended chunk by chunk (DDS
// TrajectoryChunks or the in-process collector's segments, same layout), with what GAE needs:
// where each step's next value comes from and which step continues its trajectory.
//
// Step t's next state is step t+1's observation inside a chunk, and a separately stored
// bootstrap observation at a chunk's boundary steps (every terminated or truncated step, and the
// chunk's last step). A chunk that carries on a previous chunk of the same actor, env and episode
// (its first observation equals the previous chunk's last next observation) is LINKED to it, so
// the GAE recursion runs across chunk edges; otherwise the recursion is cut there and the
// advantage bootstraps from V(next observation).
//
// Columns are samples, as everywhere in nets: obs() is obs_dim × size().
#pragma once

#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <tuple>
#include <vector>

#include "core/nets/tensor.h"
#include "core/replay/chunk_view.h"

namespace apprentice::learner::pofd {

class RolloutBatch {
 public:
  RolloutBatch(int obs_dim = 0, int act_dim = 0) : obs_dim_(obs_dim), act_dim_(act_dim) {}
  void Clear();
  // Throws Error(kInvalidArgument) on inconsistent lengths (a validated chunk never has them).
  // Needs behaviour log-probs; chunk.obs_dim / act_dim are not read (the batch has its own).
  void Append(const replay::ChunkView& chunk);

  size_t size() const { return rewards_.size(); }
  int obs_dim() const { return obs_dim_; }
  int act_dim() const { return act_dim_; }
  size_t chunks() const { return chunks_; }
  size_t links() const { return links_; }  // chunk edges joined across

  nets::ConstMatrixMap obs() const {
    return {obs_.data(), obs_dim_, static_cast<Eigen::Index>(size())};
  }
  nets::ConstMatrixMap actions() const {
    return {act_.data(), act_dim_, static_cast<Eigen::Index>(size())};
  }
  nets::ConstMatrixMap bootstrap_obs() const {
    return {boot_obs_.data(), obs_dim_,
            static_cast<Eigen::Index>(boot_obs_.size() / std::max(obs_dim_, 1))};
  }
  std::span<const float> rewards() const { return rewards_; }
  std::span<float> training_rewards() {
    return train_rewards_;
  }  // shaped in place; starts = rewards
  std::span<const float> training_rewards() const { return train_rewards_; }
  std::span<const float> dense_rewards() const { return dense_; }
  std::span<const float> log_probs() const { return logp_; }
  std::span<const uint8_t> flags() const { return flags_; }
  std::span<const uint64_t> versions() const { return versions_; }
  // Index into bootstrap_obs() of step t's next observation, or −1 (it is obs of step t+1).
  std::span<const int64_t> bootstrap_index() const { return boot_index_; }
  // The step that continues step t's trajectory in this batch, or −1 (recursion cut).
  std::span<const int64_t> continuation() const { return next_; }

 private:
  int obs_dim_, act_dim_;
  std::vector<float> obs_, act_, rewards_, train_rewards_, dense_, logp_, boot_obs_;
  std::vector<uint8_t> flags_;
  std::vector<uint64_t> versions_;
  std::vector<int64_t> boot_index_, next_;
  // Open chain ends: (stream, env) → (episode, last step index) of chunks not ended by an episode
  // end.
  std::map<std::pair<std::string, uint32_t>, std::pair<uint64_t, int64_t>> open_;
  size_t chunks_ = 0, links_ = 0;
};

// Generalised advantage estimation over a batch:
//   δ_t = r_t + γ·[¬terminated_t]·V(next_t) − V_t,   A_t = δ_t + γλ·A_{continuation(t)}
// (A of a cut step's continuation is 0). values: V(obs) (size()), next_values: V(bootstrap_obs())
// (one per bootstrap observation). Writes advantages and returns (A + V), size() each.
void ComputeGae(const RolloutBatch& batch, std::span<const float> rewards,
                std::span<const float> values, std::span<const float> bootstrap_values, float gamma,
                float lambda, std::vector<float>& advantages, std::vector<float>& returns);

}  // namespace apprentice::learner::pofd
