// Small helpers shared by the envs tests.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/common/config.h"
#include "core/envs/env.h"
#include "core/envs/random.h"

namespace apprentice::envs::testing {

// One recorded step.
struct Transition {
  std::vector<float> obs;
  StepResult result;
};

// Uniform actions inside the spec's bounds, from a seeded generator.
inline void RandomAction(const EnvSpec& spec, Rng& rng, std::vector<float>& action) {
  action.resize(spec.act_dim);
  for (int i = 0; i < spec.act_dim; ++i) {
    action[i] = static_cast<float>(rng.Uniform(spec.act_low[i], spec.act_high[i]));
  }
}

// Resets env with seed and runs up to steps random actions (action seed fixed), stopping at the
// end of the episode. The first entry holds the reset observation.
inline std::vector<Transition> Rollout(Env& env, uint64_t seed, int steps,
                                       uint64_t action_seed = 7) {
  const EnvSpec& spec = env.spec();
  std::vector<Transition> out(1);
  out[0].obs.resize(spec.obs_dim);
  env.Reset(seed, out[0].obs);
  Rng rng(action_seed);
  std::vector<float> action;
  for (int t = 0; t < steps; ++t) {
    RandomAction(spec, rng, action);
    Transition tr;
    tr.obs.resize(spec.obs_dim);
    tr.result = env.Step(action, tr.obs);
    out.push_back(tr);
    if (tr.result.terminated || tr.result.truncated) break;
  }
  return out;
}

inline Config YamlConfig(const std::string& yaml) { return Config::FromString(yaml, "test"); }

}  // namespace apprentice::envs::testing
