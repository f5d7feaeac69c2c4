#include "actor/exploration.h"

#include <algorithm>

namespace apprentice::actor {

ExplorationNoise::ExplorationNoise(NoiseType type, double sigma, double theta, int num_envs,
                                   std::vector<float> low, std::vector<float> high)
    : type_(type), sigma_(sigma), theta_(theta), num_envs_(num_envs), low_(std::move(low)),
      high_(std::move(high)), ou_state_(low_.size() * num_envs, 0.0) {}

void ExplorationNoise::Apply(std::span<float> actions, std::mt19937_64& rng) {
  const size_t m = low_.size();
  for (int e = 0; e < num_envs_; ++e)
    for (size_t i = 0; i < m; ++i) {
      float& a = actions[e * m + i];
      const double half = 0.5 * (high_[i] - low_[i]);
      double n = 0;
      if (type_ == NoiseType::kGaussian) {
        n = normal_(rng);
      } else if (type_ == NoiseType::kOrnsteinUhlenbeck) {
        double& x = ou_state_[e * m + i];
        x += -theta_ * x + normal_(rng);
        n = x;
      }
      a = std::clamp(static_cast<float>(a + sigma_ * half * n), low_[i], high_[i]);
    }
}

void ExplorationNoise::ResetEnv(int env) {
  std::fill_n(ou_state_.begin() + env * low_.size(), low_.size(), 0.0);
}

void RandomActions(std::span<float> actions, const std::vector<float>& low,
                   const std::vector<float>& high, std::mt19937_64& rng) {
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  const size_t m = low.size();
  for (size_t j = 0; j < actions.size(); ++j) actions[j] = low[j % m] + (high[j % m] - low[j % m]) * u(rng);
}

}  // namespace apprentice::actor
