// In-process rollouts for tests and benchmarks: K environments of the task stepped with the
// agent's CURRENT policy through policy::ActingPolicy (exactly what an actor runs: the same
// normalisation, sampling and behaviour log-probs), cut into one chunk per environment per
// batch with the actor's boundary semantics, so batches go through the same RolloutBatch and GAE
// as DDS chunks. Also greedy evaluation (mean action) on the dense return.
// Not thread-safe.
#pragma once

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "core/common/config.h"
#include "core/envs/batched_env.h"
#include "core/policy/acting_policy.h"
#include "learner/pofd/agent.h"
#include "learner/pofd/rollout.h"

namespace apprentice::learner::pofd {

struct EpisodeStats {
  uint64_t episodes = 0;
  double dense_return_sum = 0, sparse_return_sum = 0;
  double mean_dense() const {
    return episodes ? dense_return_sum / static_cast<double>(episodes) : 0.0;
  }
  double mean_sparse() const {
    return episodes ? sparse_return_sum / static_cast<double>(episodes) : 0.0;
  }
};

class LocalRollouts {
 public:
  LocalRollouts(const std::string& task, const Config& task_config,
                const policy::PolicyConfig& policy, int num_envs, uint64_t seed);

  // Loads the agent's weights and normaliser, then steps until batch holds ≥ steps steps
  // (steps rounded up to a multiple of num_envs). Episodes finished meanwhile go to stats().
  void Collect(const OnPolicyAgent& agent, uint64_t version, int steps, RolloutBatch& batch);
  // Mean dense return of `episodes` greedy episodes (seeds seed, seed + 1, ...) of the agent.
  double Evaluate(const OnPolicyAgent& agent, int episodes, uint64_t seed);

  const envs::EnvSpec& spec() const { return envs_.spec(); }
  // Episodes finished since the last TakeStats().
  EpisodeStats TakeStats();
  uint64_t env_steps() const { return env_steps_; }

 private:
  void Load(const OnPolicyAgent& agent);

  std::string task_;
  Config task_config_;
  envs::BatchedEnv envs_;
  policy::ActingPolicy acting_;
  std::mt19937_64 rng_;
  uint64_t env_steps_ = 0;
  EpisodeStats stats_;
  std::vector<double> dense_, sparse_;
  std::vector<bool> first_;
  std::vector<uint64_t> episode_;
};

}  // namespace apprentice::learner::pofd
