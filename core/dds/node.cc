#include "core/dds/node.h"

#include <chrono>

#include "core/common/error.h"
#include "core/dds/dds_error.h"
#include "core/dds/qos.h"

namespace apprentice::dds {

int64_t NowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

Node::Node(NodeOptions options)
    : options_(std::move(options)),
      incarnation_(static_cast<uint64_t>(NowNs())),
      participant_(options_.domain_id) {
  if (options_.run_id.empty() || options_.run_id.size() > 63)
    throw Error(ErrorCode::kInvalidArgument, "run id must have 1 to 63 characters");
  if (options_.sender_id.empty() || options_.sender_id.size() > 63)
    throw Error(ErrorCode::kInvalidArgument, "sender id must have 1 to 63 characters");
  QosPtr qos = MakePartitionQos(options_.run_id);
  publisher_ = CheckDds(dds_create_publisher(participant_.handle(), qos.get(), nullptr),
                        "creating publisher for run " + options_.run_id);
  subscriber_ = CheckDds(dds_create_subscriber(participant_.handle(), qos.get(), nullptr),
                         "creating subscriber for run " + options_.run_id);
}

dds_entity_t Node::Topic(const char* name, const dds_topic_descriptor_t* descriptor) {
  std::lock_guard lock(topics_mutex_);
  auto it = topics_.find(name);
  if (it != topics_.end()) return it->second;
  const dds_entity_t topic = CheckDds(
      dds_create_topic(participant_.handle(), descriptor, name, nullptr, nullptr),
      std::string("creating topic ") + name);
  topics_.emplace(name, topic);
  return topic;
}

}  // namespace apprentice::dds
