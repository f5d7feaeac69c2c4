// Demonstrations made inside the tests (no shipped files): a scripted CartPole balancer recorded
// with core/demos WriteDataset, and small synthetic datasets.
#pragma once

#include <cmath>
#include <random>
#include <string>

#include "core/demos/dataset.h"
#include "core/demos/writer.h"
#include "core/envs/registry.h"

namespace apprentice::pofd_testing {

// A linear balancer on the pole angle and rates: push right when 3θ + θ̇ + 0.1x + 0.3ẋ > 0.
// With probability `slip` it takes the other action (an imperfect demonstrator). Actions are the
// bin centres ±0.5 of the discrete task. Records `episodes` episodes of `task`.
inline demos::DemoDataset ScriptedCartPole(const std::string& task, int episodes, double slip,
                                           uint64_t seed) {
  auto env = envs::MakeEnv(task);
  const auto& spec = env->spec();
  demos::DemoDataset d;
  d.task = task;
  d.source = "scripted-linear-balancer";
  d.obs_dim = spec.obs_dim;
  d.act_dim = spec.act_dim;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<float> obs(spec.obs_dim), next(spec.obs_dim);
  for (int e = 0; e < episodes; ++e) {
    env->Reset(seed + 100 + e, obs);
    double ret = 0;
    for (;;) {
      const double s = 3 * obs[2] + obs[3] + 0.1 * obs[0] + 0.3 * obs[1];
      bool right = s > 0;
      if (u(rng) < slip) right = !right;
      const float a = right ? 0.5f : -0.5f;
      const envs::StepResult r = env->Step(std::span<const float>(&a, 1), next);
      d.observations.insert(d.observations.end(), obs.begin(), obs.end());
      d.actions.push_back(a);
      d.rewards.push_back(static_cast<float>(r.reward));
      d.dense_rewards.push_back(static_cast<float>(r.dense_reward));
      d.terminals.push_back(r.terminated ? 1 : 0);
      d.timeouts.push_back(!r.terminated && r.truncated ? 1 : 0);
      d.next_observations.insert(d.next_observations.end(), next.begin(), next.end());
      ret += r.dense_reward;
      obs = next;
      if (r.terminated || r.truncated) break;
    }
    d.episode_returns.push_back(ret);
  }
  return d;
}

}  // namespace apprentice::pofd_testing
