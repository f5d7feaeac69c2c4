// QoS profiles, one per kind of topic, so every process agrees on them.
#pragma once

#include <dds/dds.h>

#include <chrono>
#include <memory>
#include <string>
#include <vector>

namespace apprentice::dds {

enum class TopicKind {
  // Trajectory chunks, sample requests/replies, priority updates: reliable, keep-all, bounded
  // resource limits. A writer whose readers are full blocks (up to max_blocking) instead of
  // dropping: that is the flow control.
  kStream,
  // Policy/discriminator weights and the run config: reliable, KEEP_LAST 1, TRANSIENT_LOCAL,
  // so a late joiner gets the newest sample at once.
  kLatest,
  // Stats: best effort, KEEP_LAST 16; losing one is harmless.
  kStats,
  // Control commands: reliable, KEEP_LAST 32, volatile.
  kControl,
};

struct QosOptions {
  // kStream: samples a reader may hold before the writer blocks.
  int stream_max_samples = 512;
  // kStream/kControl: how long a write may block on flow control before it reports a timeout.
  std::chrono::milliseconds max_blocking{1000};
  // Writers only, off by default: Cyclone's write batching (what ddsperf uses). Consecutive
  // writes are packed into full packets instead of one packet (one sendmsg) per write; data goes
  // out when a packet is full, when the writer blocks on flow control, and at Writer::Flush().
  // It trades latency for throughput: a writer with it on must Flush() after each group of
  // writes (e.g. an actor's K chunks of one step), or the tail waits for the next write or for a
  // heartbeat-triggered retransmission. Every other writer keeps sending on each write.
  bool write_batching = false;
  // The partitions the endpoint joins (empty: Node::PartitionsOf its topic, by default the run's).
  std::vector<std::string> partitions;
};

struct QosDeleter {
  void operator()(dds_qos_t* qos) const { dds_delete_qos(qos); }
};
using QosPtr = std::unique_ptr<dds_qos_t, QosDeleter>;

// Every topic, reader and writer uses the XCDR1 data representation, and says so in its QoS
// (dds_qset_data_representation) rather than leaving the choice to the DDS implementation: XCDR1
// is what every DDS vendor reads and writes for these types (final structs, no optional or
// appendable members), so a reader or writer of another vendor (proto/README.md) matches and
// decodes the samples whatever a later Cyclone would pick by default. Readers list XCDR1 only;
// interop_fastdds_test checks the exchange with Fast-DDS 2.9.
inline constexpr dds_data_representation_id_t kDataRepresentation = DDS_DATA_REPRESENTATION_XCDR1;
void SetDataRepresentation(dds_qos_t* qos);

// QoS of every topic: the data representation only.
QosPtr MakeTopicQos();
// QoS for readers and writers of a topic kind (the data representation included).
QosPtr MakeEndpointQos(TopicKind kind, const QosOptions& options = {});
// Publisher/subscriber QoS confining them to one partition (one per run).
QosPtr MakePartitionQos(const std::string& partition);
QosPtr MakePartitionQos(const std::vector<std::string>& partitions);

const char* TopicKindName(TopicKind kind);

}  // namespace apprentice::dds
