// The environment interface every actor, learner and demonstrator steps, in the EnvPool spirit:
// a spec (validated once, at construction) plus Reset / Step writing straight into a caller's
// buffer, so a batch of environments can fill one contiguous observation matrix.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace apprentice::envs {

// What a learner needs to size its networks and buffers. Invariant: act_low.size() ==
// act_high.size() == act_dim, and for discrete tasks act_dim == 1 with bounds [-1, 1].
struct EnvSpec {
  std::string name;
  int obs_dim = 0;
  int act_dim = 0;
  std::vector<float> act_low;
  std::vector<float> act_high;
  int max_episode_steps = 0;  // truncation limit; the step that reaches it has truncated = true
  // Discrete tasks still take one float in [-1, 1]: ContinuousToDiscrete() bins it into
  // num_actions equal intervals, DiscreteToContinuous() gives the centre of a bin, so a
  // categorical policy and a continuous one drive the same Step().
  bool discrete = false;
  int num_actions = 0;
};

// One transition's outcome. terminated means the MDP reached an absorbing state (do not
// bootstrap); truncated means only the time limit ended it (do bootstrap). Both can be true on
// the same step; then terminated wins for the learner.
struct StepResult {
  double reward = 0.0;        // the reward the learner trains on (sparse for sparse variants)
  double dense_reward = 0.0;  // the task's dense reward, always reported, for evaluation
  bool terminated = false;
  bool truncated = false;
  bool success = false;  // the task's goal is met on this step (insertion, sparse goal, ...)
};

// An episodic task. Not thread-safe: one thread steps one Env at a time; distinct Envs (even
// clones sharing a model) may be stepped concurrently.
class Env {
 public:
  virtual ~Env() = default;
  virtual const EnvSpec& spec() const = 0;
  // Starts an episode, drawing the initial state from a generator seeded with seed, and writes
  // the first observation (spec().obs_dim floats) into obs. The same seed gives the same episode.
  virtual void Reset(uint64_t seed, std::span<float> obs) = 0;
  // Applies action (spec().act_dim floats) and writes the next observation into obs. Must not be
  // called again after a step that terminated or truncated, before Reset().
  virtual StepResult Step(std::span<const float> action, std::span<float> obs) = 0;
  // Steps taken in the current episode.
  virtual int elapsed_steps() const = 0;
  // A fresh environment of the same task and options, sharing read-only data (the MuJoCo model)
  // with this one; it must be Reset() before stepping.
  virtual std::unique_ptr<Env> Clone() const = 0;
};

// Bin a continuous action in [-1, 1] into one of n choices (values outside are clamped).
int ContinuousToDiscrete(float action, int n);
// The centre of bin i of n in [-1, 1]: ContinuousToDiscrete(DiscreteToContinuous(i, n), n) == i.
float DiscreteToContinuous(int index, int n);

}  // namespace apprentice::envs
