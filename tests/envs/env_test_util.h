// Small helpers shared by the envs tests.
#pragma once

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "core/common/config.h"
#include "core/envs/embedded_models.h"
#include "core/envs/env.h"
#include "core/envs/mujoco_env.h"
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

// The embedded MJCF text of models/<name>.xml.
inline std::string EmbeddedXml(std::string_view name) {
  for (const EmbeddedModel& m : EmbeddedModels()) {
    if (m.name == name) return std::string(m.xml);
  }
  return {};
}

// Replaces the first occurrence of from (which must exist) by to.
inline std::string Replace(std::string text, std::string_view from, std::string_view to) {
  const size_t at = text.find(from);
  if (at == std::string::npos) throw std::runtime_error("Replace: missing " + std::string(from));
  return text.replace(at, from.size(), to);
}

// The embedded model with gravity switched off and every contact disabled, so a state set by a
// test stays where it is and thresholds can be probed exactly.
inline LoadedModel FrozenModel(std::string_view name) {
  const LoadedModel loaded = LoadTaskModel(name, Config());
  mjModel* copy = mj_copyModel(nullptr, loaded.model.get());
  copy->opt.gravity[0] = copy->opt.gravity[1] = copy->opt.gravity[2] = 0.0;
  copy->opt.disableflags |= mjDSBL_CONTACT;
  return {SharedMjModel(copy, [](const mjModel* m) { mj_deleteModel(const_cast<mjModel*>(m)); }),
          "frozen:" + std::string(name)};
}

inline Config YamlConfig(const std::string& yaml) { return Config::FromString(yaml, "test"); }

}  // namespace apprentice::envs::testing
