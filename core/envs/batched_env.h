// K environments of one task stepped together, for one batched policy forward pass per step.
//
// Pipeline (EnvPool's, without the queues): the caller's K × act_dim action matrix → each env's
// Step() (on the caller's thread, or split into contiguous chunks over a small worker pool) →
// results written straight into preallocated slots: the K × obs_dim observation matrix,
// per-env StepResult, and, for envs whose episode ended, the final observation.
//
// Auto-reset happens in the same Step(): an env that terminated or truncated is reset at once,
// its row of observations() becomes the new episode's first observation, and the last
// observation of the ended episode is kept in final_observations() (for bootstrapping on
// truncation). Episode e (0, 1, ...) of env i is seeded with EpisodeSeed(seed, i, e), so env i
// follows exactly the trajectory a single env reset with those seeds would.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <exception>
#include <memory>
#include <mutex>
#include <span>
#include <string_view>
#include <thread>
#include <vector>

#include "core/common/config.h"
#include "core/envs/env.h"

namespace apprentice::envs {

// Invariants: every env is a Clone() of one prototype (MuJoCo tasks share one read-only
// mjModel, each has its own mjData); buffers are sized once, and Step() allocates nothing.
// Not thread-safe: one caller drives a BatchedEnv; the workers run only inside Step()/Reset().
class BatchedEnv {
 public:
  // num_threads ≤ 1 steps on the caller's thread; otherwise num_threads − 1 workers join it.
  BatchedEnv(const Env& prototype, int num_envs, int num_threads = 1);
  BatchedEnv(std::string_view task, const Config& config, int num_envs, int num_threads = 1);
  ~BatchedEnv();
  BatchedEnv(const BatchedEnv&) = delete;
  BatchedEnv& operator=(const BatchedEnv&) = delete;

  static uint64_t EpisodeSeed(uint64_t seed, int env_index, uint64_t episode);

  int size() const { return static_cast<int>(envs_.size()); }
  const EnvSpec& spec() const { return envs_.front()->spec(); }

  // Starts episode 0 of every env.
  void Reset(uint64_t seed);
  // actions: size() × act_dim, row-major. Throws Error(kInvalidArgument) on a wrong size.
  void Step(std::span<const float> actions);

  // size() × obs_dim, row-major: what the policy acts on next.
  std::span<const float> observations() const { return observations_; }
  // size() × obs_dim; row i is meaningful only where results()[i] terminated or truncated.
  std::span<const float> final_observations() const { return final_observations_; }
  std::span<const StepResult> results() const { return results_; }
  Env& env(int i) { return *envs_[i]; }

 private:
  void StepRange(int begin, int end);
  void WorkerLoop(int worker);
  void RunParallel();

  std::vector<std::unique_ptr<Env>> envs_;
  std::vector<float> observations_;
  std::vector<float> final_observations_;
  std::vector<StepResult> results_;
  std::vector<uint64_t> episodes_;  // episode index of each env
  uint64_t seed_ = 0;
  std::span<const float> actions_;  // valid during Step()

  // Worker pool: chunk w of the envs goes to worker w (chunk 0 to the caller).
  std::vector<std::thread> workers_;
  std::vector<std::exception_ptr> errors_;
  std::mutex mutex_;
  std::condition_variable start_;
  std::condition_variable done_;
  int chunks_ = 1;  // the caller's chunk plus one per worker
  uint64_t generation_ = 0;
  int pending_ = 0;
  bool stop_ = false;
};

}  // namespace apprentice::envs
