// Typed DDS writer. Write() stamps the header (run id, sender id, incarnation, sequence number,
// time) so no caller can forget it.
#pragma once

#include <chrono>
#include <string>
#include <thread>

#include <dds/dds.h>

#include "core/dds/dds_error.h"
#include "core/dds/node.h"
#include "core/dds/sequence.h"
#include "core/dds/topics.h"

namespace apprentice::dds {

enum class WriteResult {
  kOk,
  kTimeout,  // flow control: readers stayed full for longer than max_blocking; sample not sent
};

// Not thread-safe (one sequence counter); use one writer per thread.
template <typename T>
class Writer {
 public:
  explicit Writer(Node& node, const char* topic_name = TopicTraits<T>::kName,
                  TopicKind kind = TopicTraits<T>::kKind, const QosOptions& options = {})
      : node_(&node), topic_name_(topic_name) {
    QosPtr qos = MakeEndpointQos(kind, options);
    constexpr bool bulk = TopicTraits<T>::kBulk;
    handle_ = CheckDds(dds_create_writer(node.publisher(bulk),
                                         node.Topic(topic_name, TopicTraits<T>::Descriptor(), bulk),
                                         qos.get(), nullptr),
                       std::string("creating writer on ") + topic_name);
  }
  ~Writer() {
    if (handle_ > 0) dds_delete(handle_);
  }
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  // Fills sample.header and publishes. Blocks at most the QoS max_blocking on flow control.
  WriteResult Write(T& sample) {
    SetString(sample.header.run_id, node_->run_id());
    SetString(sample.header.sender_id, node_->sender_id());
    sample.header.incarnation = node_->incarnation();
    sample.header.seq = ++seq_;
    sample.header.stamp_ns = NowNs();
    return WriteStamped(sample);
  }

  // Publishes sample exactly as given (header included): for tests that forge headers.
  WriteResult WriteStamped(const T& sample) {
    const dds_return_t rc = dds_write(handle_, &sample);
    if (rc == DDS_RETCODE_TIMEOUT) return WriteResult::kTimeout;
    CheckDds(rc, std::string("writing to ") + topic_name_);
    return WriteResult::kOk;
  }

  int MatchedReaders() const {
    dds_publication_matched_status_t status{};
    CheckDds(dds_get_publication_matched_status(handle_, &status), "publication status");
    return static_cast<int>(status.current_count);
  }

  // Waits until at least n readers are matched; false on timeout.
  bool WaitForReaders(int n, std::chrono::milliseconds timeout) const {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (MatchedReaders() < n) {
      if (std::chrono::steady_clock::now() >= deadline) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return true;
  }

  // Waits until every matched reliable reader acknowledged what was written; false on timeout.
  bool WaitForAcks(std::chrono::milliseconds timeout) const {
    return dds_wait_for_acks(handle_, DDS_MSECS(timeout.count())) == DDS_RETCODE_OK;
  }

  uint64_t last_seq() const { return seq_; }
  dds_entity_t handle() const { return handle_; }

 private:
  Node* node_;
  const char* topic_name_;
  dds_entity_t handle_ = 0;
  uint64_t seq_ = 0;
};

}  // namespace apprentice::dds
