// Which policy network an algorithm uses and its shape, read from the run config, so that the
// learner (which trains it), the actors (which run it) and the tools (demos, videos) build
// exactly the same layout. Config fields (all optional):
//   algorithm                      ddpgfd | ddpg | td3 | pofd-ppo | pofd-trpo | ppo | trpo |
//                                  gail | bc
//   policy.kind                    deterministic | gaussian (default from the algorithm)
//   policy.hidden                  hidden widths (default [256, 256] deterministic, [64, 64]
//                                  gaussian)
//   policy.activation              relu | tanh (default relu deterministic, tanh gaussian)
//   policy.log_std_mode            state-independent | state-dependent
//   policy.initial_log_std         (default -0.5)
//   policy.normalise_observations  (default false deterministic, true gaussian)
//   policy.normaliser_min_std      floor of the normaliser's standard deviation (default 0: none)
#pragma once

#include <string>

#include "core/common/config.h"
#include "core/envs/env.h"
#include "core/nets/deterministic_policy.h"
#include "core/nets/gaussian_policy.h"

namespace apprentice::policy {

enum class PolicyKind { kDeterministic, kGaussian };

struct PolicyConfig {
  PolicyKind kind = PolicyKind::kDeterministic;
  nets::DeterministicPolicySpec deterministic;
  nets::GaussianPolicySpec gaussian;
  bool normalise_observations = false;
  float normaliser_min_std = 0.0f;  // the learner and every actor normalise alike
};

// The policy kind an algorithm trains. Throws Error(kConfig) for an unknown algorithm.
PolicyKind KindForAlgorithm(const std::string& algorithm, const std::string& source);

// Reads the policy fields of config for a task of the given spec. Throws Error(kConfig) naming
// the field on a bad value.
PolicyConfig ReadPolicyConfig(const Config& config, const envs::EnvSpec& spec);

}  // namespace apprentice::policy
