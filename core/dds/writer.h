// Typed DDS writer. Write() stamps the header (run id, sender id, incarnation, sequence number,
// time) so no caller can forget it.
//
// Write batching (QosOptions::write_batching) is per writer in this API. Cyclone 0.10 only has a
// process-wide switch (dds_write_set_batch: every domain's setting, which writers created later
// copy), so a batching writer turns that switch on for good and every writer that does not batch
// flushes after each write, which is exactly Cyclone's unbatched write path (dds_write, then
// send the packet; flushing an empty packet is a lock and a test).
#pragma once

#include <dds/dds.h>

#include <atomic>
#include <chrono>
#include <string>
#include <thread>

#include "core/dds/dds_error.h"
#include "core/dds/node.h"
#include "core/dds/sequence.h"
#include "core/dds/topics.h"

namespace apprentice::dds {

namespace detail {
// Set (for good) before the first dds_write_set_batch(true) of the process.
inline std::atomic<bool> write_batching_on{false};
}  // namespace detail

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
    // The (bulk) domain must exist before the batching switch: it only reaches existing domains.
    const dds_entity_t publisher = node.publisher(
        bulk, options.partitions.empty() ? node.PartitionsOf(topic_name) : options.partitions);
    const dds_entity_t topic = node.Topic(topic_name, TopicTraits<T>::Descriptor(), bulk);
    batching_ = options.write_batching;
    // Flag first: a non-batching writer that sees batching in Cyclone also sees the flag.
    // Before creating the writer: Cyclone 0.10.2 copies the domain's switch into a writer when
    // it is created; after as well: later versions push it down to existing writers instead.
    if (batching_) {
      detail::write_batching_on.store(true);
      dds_write_set_batch(true);
    }
    handle_ = CheckDds(dds_create_writer(publisher, topic, qos.get(), nullptr),
                       std::string("creating writer on ") + topic_name);
    if (batching_) dds_write_set_batch(true);
  }
  ~Writer() {
    if (batching_) Flush();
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
    if (!batching_ && detail::write_batching_on.load()) dds_write_flush(handle_);
    if (rc == DDS_RETCODE_TIMEOUT) return WriteResult::kTimeout;
    CheckDds(rc, std::string("writing to ") + topic_name_);
    return WriteResult::kOk;
  }

  // Sends what write batching holds back (nothing to do for a writer without batching).
  void Flush() {
    if (batching_) dds_write_flush(handle_);
  }
  bool batching() const { return batching_; }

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
  // Flushes first when batching.
  bool WaitForAcks(std::chrono::milliseconds timeout) const {
    if (batching_) dds_write_flush(handle_);
    return dds_wait_for_acks(handle_, DDS_MSECS(timeout.count())) == DDS_RETCODE_OK;
  }

  uint64_t last_seq() const { return seq_; }
  dds_entity_t handle() const { return handle_; }

 private:
  Node* node_;
  const char* topic_name_;
  dds_entity_t handle_ = 0;
  uint64_t seq_ = 0;
  bool batching_ = false;
};

}  // namespace apprentice::dds
