#include "core/dds/qos.h"

#include <vector>

namespace apprentice::dds {

void SetDataRepresentation(dds_qos_t* qos) {
  const dds_data_representation_id_t representation = kDataRepresentation;
  dds_qset_data_representation(qos, 1, &representation);
}

QosPtr MakeTopicQos() {
  QosPtr qos(dds_create_qos());
  SetDataRepresentation(qos.get());
  return qos;
}

QosPtr MakeEndpointQos(TopicKind kind, const QosOptions& options) {
  QosPtr qos(dds_create_qos());
  SetDataRepresentation(qos.get());
  const dds_duration_t blocking = DDS_MSECS(options.max_blocking.count());
  switch (kind) {
    case TopicKind::kStream:
      dds_qset_reliability(qos.get(), DDS_RELIABILITY_RELIABLE, blocking);
      dds_qset_history(qos.get(), DDS_HISTORY_KEEP_ALL, 0);
      dds_qset_resource_limits(qos.get(), options.stream_max_samples, DDS_LENGTH_UNLIMITED,
                               DDS_LENGTH_UNLIMITED);
      dds_qset_durability(qos.get(), DDS_DURABILITY_VOLATILE);
      break;
    case TopicKind::kLatest:
      dds_qset_reliability(qos.get(), DDS_RELIABILITY_RELIABLE, blocking);
      dds_qset_history(qos.get(), DDS_HISTORY_KEEP_LAST, 1);
      dds_qset_durability(qos.get(), DDS_DURABILITY_TRANSIENT_LOCAL);
      break;
    case TopicKind::kStats:
      dds_qset_reliability(qos.get(), DDS_RELIABILITY_BEST_EFFORT, 0);
      dds_qset_history(qos.get(), DDS_HISTORY_KEEP_LAST, 16);
      dds_qset_durability(qos.get(), DDS_DURABILITY_VOLATILE);
      break;
    case TopicKind::kControl:
      dds_qset_reliability(qos.get(), DDS_RELIABILITY_RELIABLE, blocking);
      dds_qset_history(qos.get(), DDS_HISTORY_KEEP_LAST, 32);
      dds_qset_durability(qos.get(), DDS_DURABILITY_VOLATILE);
      break;
  }
  return qos;
}

QosPtr MakePartitionQos(const std::string& partition) {
  QosPtr qos(dds_create_qos());
  dds_qset_partition1(qos.get(), partition.c_str());
  return qos;
}

QosPtr MakePartitionQos(const std::vector<std::string>& partitions) {
  std::vector<const char*> names;
  for (const std::string& p : partitions) names.push_back(p.c_str());
  QosPtr qos(dds_create_qos());
  dds_qset_partition(qos.get(), static_cast<uint32_t>(names.size()), names.data());
  return qos;
}

const char* TopicKindName(TopicKind kind) {
  switch (kind) {
    case TopicKind::kStream:
      return "stream";
    case TopicKind::kLatest:
      return "latest";
    case TopicKind::kStats:
      return "stats";
    case TopicKind::kControl:
      return "control";
  }
  return "?";
}

}  // namespace apprentice::dds
