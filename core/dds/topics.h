// Every topic of apprentice: its generated C type (proto/*.idl), its name and its QoS kind.
// TopicTraits<T> is the single table that writers and readers consult.
#pragma once

#include <dds/dds.h>

#include "core/dds/qos.h"
#include "proto/common.h"
#include "proto/run.h"
#include "proto/sampling.h"
#include "proto/stats.h"
#include "proto/trajectory.h"
#include "proto/weights.h"

namespace apprentice::dds {

using TrajectoryChunk = apprentice_msg_TrajectoryChunk;
using EpisodeResult = apprentice_msg_EpisodeResult;
using PolicyWeights = apprentice_msg_PolicyWeights;
using DiscriminatorWeights = apprentice_msg_DiscriminatorWeights;
using SampleRequest = apprentice_msg_SampleRequest;
using SampleReply = apprentice_msg_SampleReply;
using PriorityUpdate = apprentice_msg_PriorityUpdate;
using ReplayLimiterCounts = apprentice_msg_ReplayLimiterCounts;
using RunConfig = apprentice_msg_RunConfig;
using Control = apprentice_msg_Control;
using LearnerStats = apprentice_msg_LearnerStats;
using ActorStats = apprentice_msg_ActorStats;
using ReplayStats = apprentice_msg_ReplayStats;
using DiscriminatorStats = apprentice_msg_DiscriminatorStats;
using Header = apprentice_msg_SampleHeader;
using NamedValue = apprentice_msg_NamedValue;

template <typename T>
struct TopicTraits;

// kBulk: carried on the run's bulk-data domain (see core/dds/node.h).
#define APPRENTICE_TOPIC_ON(Type, topic_name, topic_kind, bulk)                \
  template <>                                                                  \
  struct TopicTraits<Type> {                                                   \
    static constexpr const char* kName = topic_name;                           \
    static constexpr TopicKind kKind = topic_kind;                             \
    static constexpr bool kBulk = bulk;                                        \
    static const dds_topic_descriptor_t* Descriptor() { return &Type##_desc; } \
  }
#define APPRENTICE_TOPIC(Type, topic_name, topic_kind) \
  APPRENTICE_TOPIC_ON(Type, topic_name, topic_kind, false)

APPRENTICE_TOPIC_ON(apprentice_msg_TrajectoryChunk, "apprentice_trajectory", TopicKind::kStream,
                    true);
APPRENTICE_TOPIC(apprentice_msg_EpisodeResult, "apprentice_episodes", TopicKind::kControl);
APPRENTICE_TOPIC(apprentice_msg_PolicyWeights, "apprentice_policy_weights", TopicKind::kLatest);
APPRENTICE_TOPIC(apprentice_msg_DiscriminatorWeights, "apprentice_discriminator_weights",
                 TopicKind::kLatest);
APPRENTICE_TOPIC(apprentice_msg_SampleRequest, "apprentice_sample_request", TopicKind::kStream);
APPRENTICE_TOPIC(apprentice_msg_SampleReply, "apprentice_sample_reply", TopicKind::kStream);
APPRENTICE_TOPIC(apprentice_msg_PriorityUpdate, "apprentice_priority_update", TopicKind::kStream);
// Best effort: a lost sample is replaced by the next one 20 ms later.
APPRENTICE_TOPIC(apprentice_msg_ReplayLimiterCounts, "apprentice_replay_limiter",
                 TopicKind::kStats);
APPRENTICE_TOPIC(apprentice_msg_RunConfig, "apprentice_run_config", TopicKind::kLatest);
APPRENTICE_TOPIC(apprentice_msg_Control, "apprentice_control", TopicKind::kControl);
APPRENTICE_TOPIC(apprentice_msg_LearnerStats, "apprentice_learner_stats", TopicKind::kStats);
APPRENTICE_TOPIC(apprentice_msg_ActorStats, "apprentice_actor_stats", TopicKind::kStats);
APPRENTICE_TOPIC(apprentice_msg_ReplayStats, "apprentice_replay_stats", TopicKind::kStats);
APPRENTICE_TOPIC(apprentice_msg_DiscriminatorStats, "apprentice_discriminator_stats",
                 TopicKind::kStats);

#undef APPRENTICE_TOPIC
#undef APPRENTICE_TOPIC_ON

}  // namespace apprentice::dds
