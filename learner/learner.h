// The learner process's entry point shared by every algorithm: RunLearner() reads `algorithm`
// and hands the run to that algorithm's loop. Off-policy actor–critic (ddpgfd, ddpg, td3) lives in
// learner/ddpgfd/; the on-policy POfD learners (pofd-ppo, pofd-trpo, ppo, trpo, gail, bc) plug in
// here from learner/pofd/ with the same signature. Both loops publish their weights through
// weights_publisher; the off-policy loop also uses sample_client (replay sampling with
// prefetch), learner_stats and checkpoint_file.
#pragma once

#include <string>
#include <vector>

#include "core/common/config.h"
#include "core/dds/node.h"
#include "core/runtime/config_check.h"

namespace apprentice::learner {

struct LearnerOptions {
  bool resume = false;  // continue from the checkpoint (weights, optimisers, counters, version)
  bool allow_fresh = false;  // with resume: a missing checkpoint starts fresh instead of exit 2
};

// Runs until SIGINT/SIGTERM, a STOP command or learner.max_updates; checkpoints on the way out.
// Throws apprentice::Error (kConfig for an algorithm no learner implements).
void RunLearner(dds::Node& node, const Config& config, const LearnerOptions& options);

// Whether RunLearner has a learner for this algorithm.
bool HasLearnerFor(const std::string& algorithm);

// What a launcher must start beside this learner, read with the learner's own settings readers
// (so a λ1 schedule that starts at 0, a --set override or an algorithm's default λ1 all count).
struct LearnerPlan {
  std::string algorithm;
  // An apprentice-discriminator process must publish DiscriminatorWeights: POfD/GAIL, or any
  // algorithm with learner.shaping λ1 > 0 at some point, unless learner.discriminator is local.
  bool needs_discriminator_process = false;
  runtime::SharedSettings shared;  // run.*, dds.*, demos.*, budget.* as every process reads them
  // The sections the learner owns (it rejects their unread fields), and the keys of the other
  // algorithm family's learner section (a key meant for it gets an error that says so).
  std::vector<std::string> sections;
  std::vector<runtime::ForeignKeys> foreign;
};
// Runs every settings reader the learner uses (shared settings, task, policy, the algorithm's
// learner section) without rejecting unread fields. Throws Error(kConfig) naming the field,
// exactly as RunLearner would on the same config.
LearnerPlan PlanLearner(const Config& config);
// PlanLearner, then rejects unknown sections and every unread field of the learner's sections
// (Error(kConfig): the field, the file and the closest valid key).
LearnerPlan CheckLearnerConfig(const Config& config);

}  // namespace apprentice::learner
