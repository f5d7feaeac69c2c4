// Synthetic (s, a) data for the discriminator tests: Gaussian clouds with known means.
#pragma once

#include <random>
#include <vector>

#include "core/demos/dataset.h"
#include "core/envs/env.h"

namespace apprentice::discriminator::testing {

inline envs::EnvSpec Spec(int obs = 3, int act = 1) {
  envs::EnvSpec s;
  s.name = "synthetic";
  s.obs_dim = obs;
  s.act_dim = act;
  s.act_low.assign(act, -1.0f);
  s.act_high.assign(act, 1.0f);
  s.max_episode_steps = 100;
  return s;
}

// rows × (obs + act) values drawn from N(mean, sigma²) per dimension (actions clipped to ±1).
inline void Cloud(int rows, int obs, int act, float mean, float sigma, uint64_t seed,
                  std::vector<float>& o, std::vector<float>& a) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<float> n(mean, sigma);
  o.resize(size_t(rows) * obs);
  a.resize(size_t(rows) * act);
  for (auto& v : o) v = n(rng);
  for (auto& v : a) v = std::max(-1.0f, std::min(1.0f, n(rng) * 0.5f));
}

inline demos::DemoDataset Dataset(int rows, float mean, float sigma, uint64_t seed, int obs = 3,
                                  int act = 1) {
  demos::DemoDataset d;
  d.task = "synthetic";
  d.obs_dim = obs;
  d.act_dim = act;
  Cloud(rows, obs, act, mean, sigma, seed, d.observations, d.actions);
  d.rewards.assign(rows, 0.0f);
  d.terminals.assign(rows, 0);
  d.timeouts.assign(rows, 0);
  d.timeouts.back() = 1;
  d.next_observations = d.observations;
  return d;
}

}  // namespace apprentice::discriminator::testing
