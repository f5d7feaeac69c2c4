// The observation normaliser of a run's policy, built the same way wherever the policy's inputs
// are normalised (the learners and every actor), so the statistics shipped with the weights
// mean the same on both sides: clip ±10, variance epsilon 1e-8, policy.normaliser_min_std.
#pragma once

#include "core/nets/normaliser.h"
#include "core/policy/policy_config.h"

namespace apprentice::policy {

inline nets::RunningNormaliser MakeObservationNormaliser(const PolicyConfig& config, int obs_dim) {
  return nets::RunningNormaliser(obs_dim, 10.0f, 1e-8f, config.normaliser_min_std);
}

}  // namespace apprentice::policy
