// The policy as actors, evaluators and tools run it: either network kind behind one Act(), the
// observation normaliser shipped with the weights, and loading of received weights.
#pragma once

#include <cstdint>
#include <random>
#include <span>
#include <string_view>

#include "core/nets/normaliser.h"
#include "core/policy/policy_config.h"

namespace apprentice::policy {

// Not thread-safe (network workspaces). Act() allocates nothing at a fixed batch size.
class ActingPolicy {
 public:
  ActingPolicy(const PolicyConfig& config, uint64_t seed);

  PolicyKind kind() const { return config_.kind; }
  int obs_dim() const;
  int act_dim() const;
  nets::Parameters& parameters();
  const nets::Parameters& parameters() const;

  // Loads weights (and, when normalisation is on and stats are given, the normaliser).
  // Throws Error(kLayoutMismatch) when they belong to another network; the old weights stay.
  void Load(std::string_view layout, uint64_t layout_hash, std::span<const float> values,
            const nets::NormaliserState* obs_stats);

  // obs: k × obs_dim row-major. Writes k × act_dim actions (row-major) and, for Gaussian
  // policies, k log-probabilities of the actions taken (log_probs may be empty otherwise).
  // deterministic: the mean action (Gaussian) or the plain output (deterministic); stochastic
  // Gaussian actions are sampled with rng and not clipped (the env clips; log-probs stay exact).
  void Act(std::span<const float> obs, int k, bool deterministic, std::mt19937_64& rng,
           std::span<float> actions, std::span<float> log_probs);

  const nets::RunningNormaliser& normaliser() const { return normaliser_; }

 private:
  PolicyConfig config_;
  nets::DeterministicPolicy deterministic_;
  nets::GaussianPolicy gaussian_;
  nets::RunningNormaliser normaliser_;
  nets::Matrix normalised_, sampled_;
  nets::RowVector log_probs_;
};

}  // namespace apprentice::policy
