#include "core/dds/node.h"

#include <chrono>
#include <cstdlib>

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
    : options_(std::move(options)), incarnation_(static_cast<uint64_t>(NowNs())) {
  if (options_.run_id.empty() || options_.run_id.size() > 63)
    throw Error(ErrorCode::kInvalidArgument, "run id must have 1 to 63 characters");
  if (options_.sender_id.empty() || options_.sender_id.size() > 63)
    throw Error(ErrorCode::kInvalidArgument, "sender id must have 1 to 63 characters");
  if (options_.domain_id > kMaxDomainId)
    throw Error(ErrorCode::kInvalidArgument, "domain id must be at most " +
                                                 std::to_string(kMaxDomainId) +
                                                 " (a run also uses domain id + 1)");
  std::lock_guard lock(mutex_);
  Join(false);
}

const std::string& BulkDomainConfig() {
  static const std::string config = [] {
    const char* env = std::getenv("APPRENTICE_BULK_DDS_CONFIG");
    return std::string(env != nullptr ? env : kDefaultBulkDomainConfig);
  }();
  return config;
}

Node::Membership& Node::Join(bool bulk) {
  Membership& m = bulk ? bulk_ : main_;
  if (m.participant) return m;
  auto participant = std::make_unique<Participant>(options_.domain_id + (bulk ? 1 : 0),
                                                   bulk ? BulkDomainConfig() : std::string());
  QosPtr qos = MakePartitionQos(options_.run_id);
  m.publisher = CheckDds(dds_create_publisher(participant->handle(), qos.get(), nullptr),
                         "creating publisher for run " + options_.run_id);
  m.subscriber = CheckDds(dds_create_subscriber(participant->handle(), qos.get(), nullptr),
                          "creating subscriber for run " + options_.run_id);
  m.participant = std::move(participant);
  return m;
}

dds_entity_t Node::participant(bool bulk) {
  std::lock_guard lock(mutex_);
  return Join(bulk).participant->handle();
}
dds_entity_t Node::publisher(bool bulk) {
  std::lock_guard lock(mutex_);
  return Join(bulk).publisher;
}
dds_entity_t Node::subscriber(bool bulk) {
  std::lock_guard lock(mutex_);
  return Join(bulk).subscriber;
}

dds_entity_t Node::publisher(bool bulk, const std::vector<std::string>& partitions) {
  if (partitions.empty()) return publisher(bulk);
  std::lock_guard lock(mutex_);
  Membership& m = Join(bulk);
  auto it = m.publishers.find(partitions);
  if (it != m.publishers.end()) return it->second;
  QosPtr qos = MakePartitionQos(partitions);
  const dds_entity_t p = CheckDds(dds_create_publisher(m.participant->handle(), qos.get(), nullptr),
                                  "creating publisher for partition " + partitions.front());
  m.publishers.emplace(partitions, p);
  return p;
}

dds_entity_t Node::subscriber(bool bulk, const std::vector<std::string>& partitions) {
  if (partitions.empty()) return subscriber(bulk);
  std::lock_guard lock(mutex_);
  Membership& m = Join(bulk);
  auto it = m.subscribers.find(partitions);
  if (it != m.subscribers.end()) return it->second;
  QosPtr qos = MakePartitionQos(partitions);
  const dds_entity_t s =
      CheckDds(dds_create_subscriber(m.participant->handle(), qos.get(), nullptr),
               "creating subscriber for partition " + partitions.front());
  m.subscribers.emplace(partitions, s);
  return s;
}

const std::vector<std::string>& Node::PartitionsOf(const std::string& topic) const {
  static const std::vector<std::string> kRun;
  const auto it = options_.topic_partitions.find(topic);
  return it == options_.topic_partitions.end() ? kRun : it->second;
}

dds_entity_t Node::Topic(const char* name, const dds_topic_descriptor_t* descriptor, bool bulk) {
  std::lock_guard lock(mutex_);
  Membership& m = Join(bulk);
  auto it = m.topics.find(name);
  if (it != m.topics.end()) return it->second;
  QosPtr qos = MakeTopicQos();
  const dds_entity_t topic =
      CheckDds(dds_create_topic(m.participant->handle(), descriptor, name, qos.get(), nullptr),
               std::string("creating topic ") + name);
  m.topics.emplace(name, topic);
  return topic;
}

}  // namespace apprentice::dds
