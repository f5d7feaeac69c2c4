// Exploration noise for deterministic policies, added to a K × act_dim action batch and clipped
// to the action bounds. Gaussian: a + σ·h·N(0,1); Ornstein–Uhlenbeck: a + σ·h·x with
// x ← x − θ·x + N(0,1) per env (temporally correlated), reset at each env's episode start.
// h is half the action range per dimension, so σ is relative to the range.
#pragma once

#include <random>
#include <span>
#include <vector>

#include "actor/actor_settings.h"

namespace apprentice::actor {

class ExplorationNoise {
 public:
  ExplorationNoise(NoiseType type, double sigma, double theta, int num_envs,
                   std::vector<float> low, std::vector<float> high);
  // actions: num_envs × act_dim, row-major, modified in place.
  void Apply(std::span<float> actions, std::mt19937_64& rng);
  void ResetEnv(int env);
  double sigma() const { return sigma_; }

 private:
  NoiseType type_;
  double sigma_, theta_;
  int num_envs_;
  std::vector<float> low_, high_;
  std::vector<double> ou_state_;
  std::normal_distribution<double> normal_;
};

// Uniform random actions in [low, high] (acting before the first weights arrive).
void RandomActions(std::span<float> actions, const std::vector<float>& low,
                   const std::vector<float>& high, std::mt19937_64& rng);

}  // namespace apprentice::actor
