// A demonstration dataset in memory, laid out as the D4RL HDF5 datasets are: one row per
// transition, flat row-major arrays. Episodes are not stored as such; they are derived from
// terminals | timeouts (an episode ends after a row with either flag, or at the last row).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace apprentice::demos {

// One episode as a half-open row range [begin, end). terminated: the last row has terminals=1
// (no bootstrap); truncated: the last row has timeouts=1, or the dataset ends inside the episode
// (bootstrap from next_observations). Gymnasium may set both; terminated then wins.
struct Episode {
  size_t begin = 0;
  size_t end = 0;
  bool terminated = false;
  bool truncated = false;
  size_t length() const { return end - begin; }
};

// Invariant (checked by Validate, kept by the reader): every array has the length its name
// implies for size() rows, flags are 0 or 1, every float is finite (observations, rewards and
// next_observations also within |x| <= 1e6, see dataset.cc). dense_rewards is either
// empty (the file had none) or size() long.
struct DemoDataset {
  std::string task;    // e.g. "Hopper"; "" when the file did not say
  std::string source;  // how the data was made ("scripted", "expert-ckpt-120k+noise0.1", ...)
  int obs_dim = 0;
  int act_dim = 0;
  std::vector<float> observations;       // size() × obs_dim
  std::vector<float> actions;            // size() × act_dim
  std::vector<float> rewards;            // size(): the training (sparse) reward
  std::vector<float> dense_rewards;      // size() or empty
  std::vector<uint8_t> terminals;        // size(), 0/1
  std::vector<uint8_t> timeouts;         // size(), 0/1
  std::vector<float> next_observations;  // size() × obs_dim
  // Dense return of each episode when the writer knew it (attribute episode_returns); the reader
  // fills it from the file, or computes it from the rewards when the file has none.
  std::vector<double> episode_returns;

  size_t size() const { return rewards.size(); }
  const float* observation(size_t row) const { return observations.data() + row * obs_dim; }
  const float* action(size_t row) const { return actions.data() + row * act_dim; }
  const float* next_observation(size_t row) const {
    return next_observations.data() + row * obs_dim;
  }

  // Episodes in row order, O(size()).
  std::vector<Episode> Episodes() const;
  // Sum of dense_rewards (or rewards when there are none) per episode.
  std::vector<double> ComputeEpisodeReturns() const;
};

// Throws Error(kDataFile, "<source>: field '<name>': ...") naming the first broken field.
// source is the file name (or "<memory>" for data about to be written).
void Validate(const DemoDataset& data, std::string_view source);

// The first `episodes` episodes of data (all when episodes ≤ 0 or ≥ the count): a run's
// demos.episodes, so one file serves studies of 1, 5 or 20 demonstrations.
DemoDataset FirstEpisodes(const DemoDataset& data, int episodes);

}  // namespace apprentice::demos
