// One process's membership of one run: a participant on the run's domain, and a publisher and
// subscriber confined to the run's partition, so concurrent runs never see each other.
// Topics are created once per name and shared by the node's writers and readers.
#pragma once

#include <cstdint>
#include <map>
#include <mutex>
#include <string>

#include <dds/dds.h>

#include "core/dds/participant.h"

namespace apprentice::dds {

struct NodeOptions {
  uint32_t domain_id = 0;
  std::string run_id;     // also the DDS partition
  std::string sender_id;  // this process's name within the run, e.g. "actor-3"
};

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

  dds_entity_t participant() const { return participant_.handle(); }
  dds_entity_t publisher() const { return publisher_; }
  dds_entity_t subscriber() const { return subscriber_; }
  // The topic of that name and type, created on first use. Thread-safe.
  dds_entity_t Topic(const char* name, const dds_topic_descriptor_t* descriptor);

 private:
  NodeOptions options_;
  uint64_t incarnation_;
  Participant participant_;
  dds_entity_t publisher_ = 0;
  dds_entity_t subscriber_ = 0;
  std::mutex topics_mutex_;
  std::map<std::string, dds_entity_t> topics_;
};

// Wall clock in nanoseconds (CLOCK_REALTIME), as put in headers.
int64_t NowNs();

}  // namespace apprentice::dds
