// The one interface every source of demonstration actions implements (a policy snapshot, the
// Ceres IK insertion script, the shooting MPC, the analytic classic-control controllers, the
// humanoid's balance LQR), and the recorder that turns episodes of any of them into a DemoDataset.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "core/demos/dataset.h"
#include "core/envs/env.h"

namespace apprentice::demo_tools {

// Not thread-safe. A demonstrator is bound to one Env (the one passed to Act) for an episode.
class Demonstrator {
 public:
  virtual ~Demonstrator() = default;
  // Called right after env.Reset(seed, obs), before the first Act of the episode.
  virtual void BeginEpisode(envs::Env& env, std::span<const float> obs) {
    (void)env;
    (void)obs;
  }
  // Writes spec().act_dim floats: the noiseless action for env's current state (obs is the
  // observation env returned last).
  virtual void Act(envs::Env& env, std::span<const float> obs, std::span<float> action) = 0;
};

struct EpisodeSummary {
  int steps = 0;
  double dense_return = 0.0;
  double sparse_return = 0.0;  // the task's training reward (sparse for sparse variants)
  bool terminated = false;
  bool truncated = false;
  bool success = false;  // some step of the episode reported success
};

struct RecordOptions {
  int episodes = 1;
  // Episode j starts from env.Reset(seed + j); the noise generator is seeded from seed too, so a
  // recording is a function of (demonstrator, options).
  uint64_t seed = 1;
  // Gaussian noise added to every action, σ in units of half the action range (a σ of 0.1 on
  // InvertedPendulum's [-3, 3] is 0.3), then clipped to the bounds. Discrete tasks: the noise is
  // added to the continuous value before it is binned.
  double action_noise = 0.0;
  // > 0: every episode is cut after this many steps (its last row gets timeouts = 1).
  int truncate_steps = 0;
  // Called after each episode (for progress output); may be empty.
  std::function<void(int episode, const EpisodeSummary&)> on_episode;
  // Polled before every step (may be empty); true: Record returns the episodes finished so far
  // and drops the unfinished one (apprentice-demos stops this way on Ctrl-C).
  std::function<bool()> stop_requested;
};

// Plays options.episodes episodes of demonstrator on env and records every transition:
// rewards = StepResult::reward (the training reward), dense_rewards = StepResult::dense_reward,
// terminals = terminated, timeouts = truncated (time limit) or cut by truncate_steps,
// episode_returns = dense returns. Discrete tasks store the centre of the chosen bin, so the
// stored action replays exactly. task = env.spec().name.
demos::DemoDataset Record(envs::Env& env, Demonstrator& demonstrator, const RecordOptions& options,
                          const std::string& source,
                          std::vector<EpisodeSummary>* summaries = nullptr);

// The same per-episode numbers, read back from a dataset (sparse = sum of rewards, dense = sum of
// dense_rewards, or of rewards when the file has none).
std::vector<EpisodeSummary> Summarise(const demos::DemoDataset& data);

}  // namespace apprentice::demo_tools
