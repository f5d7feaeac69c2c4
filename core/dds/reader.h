// Typed DDS reader: waits on a waitset with a timeout, takes samples as loans (no copy), and
// returns the loans even when the callback throws. Close() wakes a waiting thread.
#pragma once

#include <atomic>
#include <chrono>
#include <string>
#include <vector>

#include <dds/dds.h>

#include "core/dds/dds_error.h"
#include "core/dds/node.h"
#include "core/dds/topics.h"
#include "core/dds/validation.h"

namespace apprentice::dds {

// Take() and Wait() are for one thread at a time; Close() may be called from any thread.
template <typename T>
class Reader {
 public:
  explicit Reader(Node& node, const char* topic_name = TopicTraits<T>::kName,
                  TopicKind kind = TopicTraits<T>::kKind, const QosOptions& options = {},
                  size_t max_take = 64)
      : topic_name_(topic_name), buffers_(max_take, nullptr), infos_(max_take) {
    QosPtr qos = MakeEndpointQos(kind, options);
    constexpr bool bulk = TopicTraits<T>::kBulk;
    handle_ = CheckDds(dds_create_reader(node.subscriber(bulk),
                                         node.Topic(topic_name, TopicTraits<T>::Descriptor(), bulk),
                                         qos.get(), nullptr),
                       std::string("creating reader on ") + topic_name);
    waitset_ = CheckDds(dds_create_waitset(node.participant(bulk)), "creating waitset");
    condition_ = CheckDds(dds_create_readcondition(handle_, DDS_ANY_STATE), "read condition");
    guard_ = CheckDds(dds_create_guardcondition(node.participant(bulk)), "guard condition");
    CheckDds(dds_waitset_attach(waitset_, condition_, 0), "attaching read condition");
    CheckDds(dds_waitset_attach(waitset_, guard_, 1), "attaching guard condition");
  }
  ~Reader() {
    // The waitset and guard belong to the participant; delete them with the reader.
    if (waitset_ > 0) dds_delete(waitset_);
    if (guard_ > 0) dds_delete(guard_);
    if (handle_ > 0) dds_delete(handle_);
  }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  // True when samples are available; false after the timeout or once Close() was called.
  bool Wait(std::chrono::milliseconds timeout) {
    if (closed_) return false;
    dds_attach_t triggered[2];
    const dds_return_t n =
        CheckDds(dds_waitset_wait(waitset_, triggered, 2, DDS_MSECS(timeout.count())),
                 std::string("waiting on ") + topic_name_);
    for (dds_return_t i = 0; i < n; ++i)
      if (triggered[i] == 0) return !closed_;
    return false;
  }

  void Close() {
    closed_ = true;
    dds_set_guardcondition(guard_, true);
  }
  bool closed() const { return closed_; }

  // Takes up to max_take samples and calls on_sample(const T&) for each one with data. The
  // reference is to loaned memory: copy what must outlive the call. Returns the count.
  template <typename F>
  size_t Take(F&& on_sample) {
    std::fill(buffers_.begin(), buffers_.end(), nullptr);
    const dds_return_t n =
        CheckDds(dds_take(handle_, buffers_.data(), infos_.data(), buffers_.size(),
                          static_cast<uint32_t>(buffers_.size())),
                 std::string("taking from ") + topic_name_);
    struct LoanGuard {
      Reader* self;
      dds_return_t n;
      ~LoanGuard() {
        if (n > 0) dds_return_loan(self->handle_, self->buffers_.data(), n);
      }
    } guard{this, n};
    size_t delivered = 0;
    for (dds_return_t i = 0; i < n; ++i) {
      if (!infos_[i].valid_data) continue;
      on_sample(*static_cast<const T*>(buffers_[i]));
      ++delivered;
    }
    return delivered;
  }

  // As Take, but only samples the validator accepts reach on_sample; rejects are counted by
  // the validator. Returns the number accepted.
  template <typename F>
  size_t TakeValid(Validator<T>& validator, F&& on_sample) {
    size_t accepted = 0;
    Take([&](const T& sample) {
      if (validator.Accept(sample)) {
        on_sample(sample);
        ++accepted;
      }
    });
    return accepted;
  }

  int MatchedWriters() const {
    dds_subscription_matched_status_t status{};
    CheckDds(dds_get_subscription_matched_status(handle_, &status), "subscription status");
    return static_cast<int>(status.current_count);
  }

  dds_entity_t handle() const { return handle_; }

 private:
  const char* topic_name_;
  dds_entity_t handle_ = 0;
  dds_entity_t waitset_ = 0;
  dds_entity_t condition_ = 0;
  dds_entity_t guard_ = 0;
  std::vector<void*> buffers_;
  std::vector<dds_sample_info_t> infos_;
  std::atomic<bool> closed_{false};
};

}  // namespace apprentice::dds
