// The common body of every concrete task: step counting, time-limit truncation, argument checks
// and the seeded generator. Tasks implement ResetState / Advance / Observe only.
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include "core/common/config.h"
#include "core/envs/env.h"
#include "core/envs/random.h"

namespace apprentice::envs {

// Invariant: elapsed_steps() <= spec().max_episode_steps; truncated is set exactly on the step
// that reaches the limit, and never by the task itself.
class EpisodicEnv : public Env {
 public:
  const EnvSpec& spec() const final { return spec_; }
  void Reset(uint64_t seed, std::span<float> obs) final;
  StepResult Step(std::span<const float> action, std::span<float> obs) final;
  int elapsed_steps() const final { return steps_; }

 protected:
  // Reads the options every task shares from config: max_episode_steps.
  EpisodicEnv(EnvSpec spec, const Config& config);

  // Draws the initial state.
  virtual void ResetState(Rng& rng) = 0;
  // Advances one (possibly frame-skipped) step; fills reward, dense_reward, terminated, success.
  virtual StepResult Advance(std::span<const float> action) = 0;
  // Writes spec().obs_dim floats.
  virtual void Observe(std::span<float> obs) const = 0;

  Rng& rng() { return rng_; }
  // For constructors that learn part of the spec from a model (action bounds).
  EnvSpec& mutable_spec() { return spec_; }

 private:
  EnvSpec spec_;
  Rng rng_;
  int steps_ = 0;
};

// A box-action spec with the same bounds on every dimension.
EnvSpec BoxSpec(std::string name, int obs_dim, int act_dim, float low, float high,
                int max_episode_steps);

}  // namespace apprentice::envs
