// One process's membership of one run: a participant on the run's domain, and a publisher and
// subscriber confined to the run's partition, so concurrent runs never see each other.
// Topics are created once per name and shared by the node's writers and readers.
//
// Bulk topics (trajectory chunks, see TopicTraits::kBulk) live on a second participant on
// domain + 1. Why: Cyclone delivers into a full KEEP_ALL reader by retrying on its receive
// thread, which is shared by every topic of a domain. That retry is the flow control that makes
// actors wait while the replay server's rate limiter holds inserts back; on its own domain it
// stalls only the chunk stream, never sample requests, weights, control or stats. A run
// therefore uses domains D and D + 1.
#pragma once

#include <dds/dds.h>

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "core/dds/participant.h"

namespace apprentice::dds {

struct NodeOptions {
  uint32_t domain_id = 0;
  std::string run_id;     // also the DDS partition
  std::string sender_id;  // this process's name within the run, e.g. "actor-3"
  // Topics whose writers and readers join these partitions instead of the run's (replay shards,
  // core/replay/shards.h); every other topic stays in the run's partition.
  std::map<std::string, std::vector<std::string>> topic_partitions;
};

inline constexpr uint32_t kMaxDomainId = 231;

// Cyclone settings appended to the profile for the bulk domain only (this process's, when it
// creates that domain). Why: flow control should stop an actor a few chunks after a
// rate-limited replay server stops taking. With Cyclone's defaults the writer keeps up to 500 kB
// unacknowledged (WhcHigh) and the reader side acknowledges up to 256 samples into its delivery
// queue, so an actor would run hundreds of chunks ahead and the updates-per-env-step ratio would
// not hold. Here: WhcHigh 128 kB (~50 Hopper chunks; 32 kB halves the chunk rate, 128 kB keeps
// ~0.9 of it), delivery queue 16. Heartbeats every 5 ms (Cyclone: 100 ms) while data is
// unacknowledged: an actor stops stepping while actor.publish_backlog chunks are unacknowledged,
// and readers acknowledge only in answer to a heartbeat; at 100 ms a Hopper actor made ~740 env
// steps/s instead of ~6500.
// What 128 kB costs, and why it stays: a writer that reaches WhcHigh blocks until its readers
// acknowledged all but WhcLow (1 kB), so a stream that never pauses (scripts/bench/dds.sh) stops
// and restarts every ~30 chunks: 0.51 instead of 0.39 syscalls and ~0.2 instead of ~0.06 context
// switches per 4 KiB chunk on each side (perf stat), and slower CPUs, whose acknowledgement round
// trip is longer, lose more. Cyclone's 500 kB avoids that, but lets one writer that does not
// count its chunks in flight (the replay benchmark's publishers, test peers) put ~120 chunks
// before the replay server's 32-chunk reader; a full reader makes Cyclone's receive thread retry
// the delivery, and the stream then crawled at 3-9k chunks/s (vs 50-110k) on a waitset reader.
// The actor itself stops at actor.publish_backlog (16) chunks in flight either way.
// APPRENTICE_BULK_DDS_CONFIG replaces this text (e.g. for a LAN).
inline constexpr const char* kDefaultBulkDomainConfig =
    "<Internal><DeliveryQueueMaxSamples>16</DeliveryQueueMaxSamples>"
    "<Watermarks><WhcHigh>128kB</WhcHigh></Watermarks>"
    "<HeartbeatInterval min=\"1 ms\" minsched=\"2 ms\">5 ms</HeartbeatInterval></Internal>";
const std::string& BulkDomainConfig();

// Invariant: every Writer/Reader made from a Node is destroyed before the Node.
class Node {
 public:
  explicit Node(NodeOptions options);
  Node(const Node&) = delete;
  Node& operator=(const Node&) = delete;

  const std::string& run_id() const { return options_.run_id; }
  const std::string& sender_id() const { return options_.sender_id; }
  uint32_t domain_id() const { return options_.domain_id; }
  // Start time of this process's node (ns), sent in every header as the incarnation.
  uint64_t incarnation() const { return incarnation_; }

  // bulk: the participant (and its publisher/subscriber) of the bulk-data domain, created on
  // first use. Thread-safe.
  dds_entity_t participant(bool bulk = false);
  dds_entity_t publisher(bool bulk = false);
  dds_entity_t subscriber(bool bulk = false);
  // A publisher/subscriber confined to these partitions (empty: the run's), created on first use.
  dds_entity_t publisher(bool bulk, const std::vector<std::string>& partitions);
  dds_entity_t subscriber(bool bulk, const std::vector<std::string>& partitions);
  // The partitions a topic's endpoints join: NodeOptions::topic_partitions, else empty (the run's).
  const std::vector<std::string>& PartitionsOf(const std::string& topic) const;
  // The topic of that name and type on the (bulk) participant, created on first use. Thread-safe.
  dds_entity_t Topic(const char* name, const dds_topic_descriptor_t* descriptor, bool bulk = false);

 private:
  struct Membership {
    std::unique_ptr<Participant> participant;
    dds_entity_t publisher = 0;
    dds_entity_t subscriber = 0;
    std::map<std::string, dds_entity_t> topics;
    // Publishers/subscribers of other partitions, by partition list.
    std::map<std::vector<std::string>, dds_entity_t> publishers, subscribers;
  };
  Membership& Join(bool bulk);  // caller holds mutex_

  NodeOptions options_;
  uint64_t incarnation_;
  std::mutex mutex_;
  Membership main_, bulk_;
};

// Wall clock in nanoseconds (CLOCK_REALTIME), as put in headers.
int64_t NowNs();

}  // namespace apprentice::dds
