// The on-policy learners of apprentice (pofd-ppo, pofd-trpo, ppo, trpo, gail, bc) as a DDS process
// loop; learner/pofd/README.md describes it. Entry point for apprentice-learner's dispatch:
//   if (pofd::IsOnPolicyAlgorithm(algorithm)) return pofd::RunOnPolicyLearner(node, config,
//   options.resume);
#pragma once

#include <cstdint>

#include "core/common/config.h"
#include "core/dds/node.h"
#include "learner/pofd/settings.h"

namespace apprentice::learner::pofd {

struct OnPolicyCounters {
  uint64_t iterations = 0, policy_version = 0, env_steps = 0;
  uint64_t stale_chunks = 0, stale_steps = 0, overflow_chunks = 0, ignored_chunks = 0;
  uint64_t discriminator_loads = 0;
};

// Runs until SIGINT/SIGTERM, a STOP command, learner.max_iterations or learner.max_env_steps;
// checkpoints on the way out. resume: continue from learner.checkpoint.path. Throws
// apprentice::Error (kConfig for a bad config, kCorrupt for a bad checkpoint, kDataFile for bad
// demonstrations).
OnPolicyCounters RunOnPolicyLearner(dds::Node& node, const Config& config, bool resume,
                                    bool allow_fresh = false);

}  // namespace apprentice::learner::pofd
