#include "core/envs/episodic_env.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "core/common/error.h"

namespace apprentice::envs {

EpisodicEnv::EpisodicEnv(EnvSpec spec, const Config& config) : spec_(std::move(spec)) {
  spec_.max_episode_steps = config.Get<int>("max_episode_steps", spec_.max_episode_steps, {"truncation limit (steps)", 1});
  if (spec_.max_episode_steps <= 0) {
    throw Error(ErrorCode::kConfig, config.source() + ": " + spec_.name +
                                        ": max_episode_steps must be positive, got " +
                                        std::to_string(spec_.max_episode_steps));
  }
}

void EpisodicEnv::Reset(uint64_t seed, std::span<float> obs) {
  if (obs.size() != static_cast<size_t>(spec_.obs_dim)) {
    throw Error(ErrorCode::kInvalidArgument,
                spec_.name + ": Reset() needs an observation buffer of " +
                    std::to_string(spec_.obs_dim) + " floats, got " + std::to_string(obs.size()));
  }
  rng_.Seed(seed);
  steps_ = 0;
  ResetState(rng_);
  Observe(obs);
}

StepResult EpisodicEnv::Step(std::span<const float> action, std::span<float> obs) {
  if (action.size() != static_cast<size_t>(spec_.act_dim) ||
      obs.size() != static_cast<size_t>(spec_.obs_dim)) {
    throw Error(ErrorCode::kInvalidArgument,
                spec_.name + ": Step() needs " + std::to_string(spec_.act_dim) + " actions and " +
                    std::to_string(spec_.obs_dim) + " observation floats, got " +
                    std::to_string(action.size()) + " and " + std::to_string(obs.size()));
  }
  StepResult result = Advance(action);
  ++steps_;
  result.truncated = steps_ >= spec_.max_episode_steps;
  Observe(obs);
  return result;
}

EnvSpec BoxSpec(std::string name, int obs_dim, int act_dim, float low, float high,
                int max_episode_steps) {
  EnvSpec spec;
  spec.name = std::move(name);
  spec.obs_dim = obs_dim;
  spec.act_dim = act_dim;
  spec.act_low.assign(act_dim, low);
  spec.act_high.assign(act_dim, high);
  spec.max_episode_steps = max_episode_steps;
  return spec;
}

int ContinuousToDiscrete(float action, int n) {
  if (!(action > -1.0f)) return 0;  // also catches NaN
  const int bin = static_cast<int>(std::floor((action + 1.0f) * 0.5f * static_cast<float>(n)));
  return std::clamp(bin, 0, n - 1);
}

float DiscreteToContinuous(int index, int n) {
  return -1.0f + (2.0f * static_cast<float>(index) + 1.0f) / static_cast<float>(n);
}

}  // namespace apprentice::envs
