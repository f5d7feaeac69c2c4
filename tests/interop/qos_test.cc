// Every topic, reader and writer states its data representation (XCDR1) in its QoS, so another
// DDS vendor's endpoints match and decode what apprentice sends (proto/README.md).
#include "core/dds/qos.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "core/dds/node.h"
#include "core/dds/reader.h"
#include "core/dds/topics.h"
#include "core/dds/writer.h"
#include "tests/common/subprocess.h"

namespace apprentice::dds {
namespace {

// The representations a QoS object lists; {-1} when it sets none.
std::vector<int> Representations(const dds_qos_t* qos) {
  uint32_t n = 0;
  dds_data_representation_id_t* values = nullptr;
  if (!dds_qget_data_representation(qos, &n, &values)) return {-1};
  std::vector<int> out(values, values + n);
  dds_free(values);
  return out;
}

std::vector<int> EntityRepresentations(dds_entity_t entity) {
  QosPtr qos(dds_create_qos());
  EXPECT_EQ(dds_get_qos(entity, qos.get()), DDS_RETCODE_OK);
  return Representations(qos.get());
}

const std::vector<int> kXcdr1{DDS_DATA_REPRESENTATION_XCDR1};

TEST(InteropQosTest, EveryTopicKindAndTheTopicQosSayXcdr1) {
  for (TopicKind kind :
       {TopicKind::kStream, TopicKind::kLatest, TopicKind::kStats, TopicKind::kControl}) {
    EXPECT_EQ(Representations(MakeEndpointQos(kind).get()), kXcdr1) << TopicKindName(kind);
    QosOptions batching;
    batching.write_batching = true;
    EXPECT_EQ(Representations(MakeEndpointQos(kind, batching).get()), kXcdr1);
  }
  EXPECT_EQ(Representations(MakeTopicQos().get()), kXcdr1);
  EXPECT_EQ(kDataRepresentation, DDS_DATA_REPRESENTATION_XCDR1);
}

template <typename T>
void ExpectXcdr1Endpoints(Node& node) {
  const char* name = TopicTraits<T>::kName;
  Writer<T> writer(node);
  Reader<T> reader(node);
  EXPECT_EQ(EntityRepresentations(writer.handle()), kXcdr1) << "writer of " << name;
  EXPECT_EQ(EntityRepresentations(reader.handle()), kXcdr1) << "reader of " << name;
  const dds_entity_t topic = node.Topic(name, TopicTraits<T>::Descriptor(), TopicTraits<T>::kBulk);
  EXPECT_EQ(EntityRepresentations(topic), kXcdr1) << "topic " << name;
}

template <typename... Ts>
void ExpectAll(Node& node) {
  (ExpectXcdr1Endpoints<Ts>(node), ...);
}

TEST(InteropQosTest, EveryTopicsReadersWritersAndTopicCarryXcdr1) {
  Node node({0, testing::UniqueRunId("interop-qos"), "qos-test"});
  ExpectAll<TrajectoryChunk, EpisodeResult, PolicyWeights, DiscriminatorWeights, SampleRequest,
            SampleReply, PriorityUpdate, RunConfig, Control, LearnerStats, ActorStats, ReplayStats,
            DiscriminatorStats, ReplayLimiterCounts>(node);
}

}  // namespace
}  // namespace apprentice::dds
