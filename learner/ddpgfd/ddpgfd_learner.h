// The learner process loop for ddpgfd / ddpg / td3:
//   [resume from checkpoint] → publish the run config → pretraining on demo-only batches
//   (learner.pretrain.steps; not rate limited) → training on the configured table, one update
//   per batch (the replay server's rate limiter holds updates per env step) → exit.
// Every batch: agent update, PriorityUpdate in bulk (prioritized table), weights every
// learner.publish_every updates, stats every learner.stats_period_s, checkpoint every
// learner.checkpoint.every_s, on the control checkpoint command, SIGTERM/SIGINT, and at exit.
#pragma once

#include "core/common/config.h"
#include "core/dds/node.h"
#include "learner/learner.h"

namespace apprentice::learner::ddpgfd {

void RunDdpgfdLearner(dds::Node& node, const Config& config, const LearnerOptions& options);

}  // namespace apprentice::learner::ddpgfd
