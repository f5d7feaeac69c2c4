// Random InvertedPendulum-sized demonstrations for learner process tests that need a demo file
// but not a good demonstrator (pretraining runs on them; returns do not matter).
#pragma once

#include <filesystem>
#include <random>
#include <string>

#include "core/demos/writer.h"

namespace apprentice::learner::testing {

// 400 steps, episodes of 100 (terminated), reward 1; written to dir/demos.h5.
inline std::string WriteRandomDemos(const std::filesystem::path& dir, unsigned seed) {
  demos::DemoDataset d;
  d.task = "inverted-pendulum";
  d.obs_dim = 4;
  d.act_dim = 1;
  std::mt19937 rng(seed);
  std::normal_distribution<float> normal(0, 0.1f);
  for (int i = 0; i < 400; ++i) {
    for (int k = 0; k < 4; ++k) d.observations.push_back(normal(rng));
    for (int k = 0; k < 4; ++k) d.next_observations.push_back(normal(rng));
    d.actions.push_back(normal(rng));
    d.rewards.push_back(1);
    d.terminals.push_back(i % 100 == 99);
    d.timeouts.push_back(0);
  }
  const std::string path = (dir / "demos.h5").string();
  demos::WriteDataset(path, d);
  return path;
}

}  // namespace apprentice::learner::testing
