// Typed DDS reader: waits on a waitset with a timeout, takes samples into buffers it keeps and
// reuses, and delivers them to a callback. Close() wakes a waiting thread.
//
// Why not loans: in Cyclone 0.10 returning a loan frees every taken sample's sequences and zeroes
// the whole loan (max_take samples), and the next take allocates the sequences again. Taken one
// or two at a time (as a consumer that keeps up does), that is the subscriber's largest cost
// (memset alone ~13% of its CPU at 4 KiB chunks). Taking into the reader's own samples, as
// ddsperf does, lets Cyclone deserialise straight into sequence buffers it already allocated
// (it grows them when a sample needs more). Each slot keeps its largest buffers until the
// reader goes: at most max_take times the largest sample seen.
//
// Two ways to receive, one at a time per reader:
//  - Wait() + Take()/TakeValid() on the caller's thread. Each wake-up of that thread is a
//    hand-off from Cyclone's receive thread (futex wake, context switch); when the consumer keeps
//    up, that happens for nearly every sample, which costs more CPU than the sample itself
//    (measured: ddsperf's own "sub waitset" mode runs at about half its default rate).
//  - Listen()/ListenValid(): on_sample runs on Cyclone's receive thread as data arrives (a
//    DATA_AVAILABLE listener that takes everything available in batches of max_take, as
//    ddsperf's default "sub listener" mode does): no hand-off, for high-rate streams.
//
// Coalesced wake-ups (on by default for bulk topics, i.e. trajectory chunks; see
// CoalesceWakeups): a consumer that must take on its own thread (the replay server, whose rate
// limiter blocks while it inserts) and keeps up with the stream empties the reader at every
// wake-up, so Cyclone wakes it for nearly every sample: a futex wake on the receive thread, a
// futex wait and a context switch here, 1-1.7 syscalls and 0.4-0.9 context switches per 4 KiB
// chunk (perf stat on scripts/bench/dds.sh's subscriber), against 0.45 and 0.15 when taking on
// the receive thread. Cyclone signals a
// waitset only when the read condition turns from untriggered to triggered, so once woken this
// reader sleeps for the time the recent arrival rate needs to bring a quarter of its resource
// limit (at most 1 ms), then returns: one futex and one timer wake-up per batch instead of per
// sample, the same on any CPU. It only sleeps when that gathers at least two samples, so a slow
// stream is delivered as before; the price is that latency, bounded by 1 ms. Batches freed on
// this thread made glibc trim and regrow the receive thread's arena; such a reader makes the
// process keep freed memory instead (core/dds/heap_retention.h).
#pragma once

#include <dds/dds.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include "core/dds/dds_error.h"
#include "core/dds/heap_retention.h"
#include "core/dds/node.h"
#include "core/dds/topics.h"
#include "core/dds/validation.h"

namespace apprentice::dds {

namespace detail {
// max_take samples of one type, zeroed once, freed (contents included) with the reader.
class SampleSlots {
 public:
  SampleSlots(const dds_topic_descriptor_t* descriptor, size_t size, size_t n)
      : descriptor_(descriptor), size_(size), samples_(n, nullptr), infos_(n) {}
  ~SampleSlots() {
    for (void* p : samples_)
      if (p != nullptr) dds_sample_free(p, descriptor_, DDS_FREE_ALL);
  }
  SampleSlots(const SampleSlots&) = delete;
  SampleSlots& operator=(const SampleSlots&) = delete;

  void** samples() {
    if (!samples_.empty() && samples_[0] == nullptr)
      for (void*& p : samples_) p = dds_alloc(size_);  // zeroed: empty sequences
    return samples_.data();
  }
  dds_sample_info_t* infos() { return infos_.data(); }
  uint32_t size() const { return static_cast<uint32_t>(samples_.size()); }
  const void* sample(size_t i) const { return samples_[i]; }

 private:
  const dds_topic_descriptor_t* descriptor_;
  size_t size_;
  std::vector<void*> samples_;
  std::vector<dds_sample_info_t> infos_;
};
}  // namespace detail

// Take() and Wait() are for one thread at a time; Close() may be called from any thread.
template <typename T>
class Reader {
 public:
  explicit Reader(Node& node, const char* topic_name = TopicTraits<T>::kName,
                  TopicKind kind = TopicTraits<T>::kKind, const QosOptions& options = {},
                  size_t max_take = 64)
      : topic_name_(topic_name),
        coalesce_(TopicTraits<T>::kBulk),
        coalesce_target_(std::clamp(options.stream_max_samples / 4, 1, 64)),
        slots_(TopicTraits<T>::Descriptor(), sizeof(T), max_take),
        peek_slots_(TopicTraits<T>::Descriptor(), sizeof(T), max_take),
        listen_slots_(TopicTraits<T>::Descriptor(), sizeof(T), max_take) {
    QosPtr qos = MakeEndpointQos(kind, options);
    constexpr bool bulk = TopicTraits<T>::kBulk;
    const std::vector<std::string>& partitions =
        options.partitions.empty() ? node.PartitionsOf(topic_name) : options.partitions;
    handle_ = CheckDds(dds_create_reader(node.subscriber(bulk, partitions),
                                         node.Topic(topic_name, TopicTraits<T>::Descriptor(), bulk),
                                         qos.get(), nullptr),
                       std::string("creating reader on ") + topic_name);
    waitset_ = CheckDds(dds_create_waitset(node.participant(bulk)), "creating waitset");
    condition_ = CheckDds(dds_create_readcondition(handle_, DDS_ANY_STATE), "read condition");
    guard_ = CheckDds(dds_create_guardcondition(node.participant(bulk)), "guard condition");
    CheckDds(dds_waitset_attach(waitset_, condition_, 0), "attaching read condition");
    CheckDds(dds_waitset_attach(waitset_, guard_, 1), "attaching guard condition");
    if (coalesce_) RetainFreedHeap();  // batches freed here: core/dds/heap_retention.h
  }
  ~Reader() {
    StopListening();
    // The waitset and guard belong to the participant; delete them with the reader.
    if (waitset_ > 0) dds_delete(waitset_);
    if (guard_ > 0) dds_delete(guard_);
    if (handle_ > 0) dds_delete(handle_);
  }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  // True when samples are available; false after the timeout, a Wake() or once Close() was called.
  // With coalesced wake-ups (see the top of this file), a wait that blocked may sleep up to 1 ms
  // after the first sample arrived before it returns.
  bool Wait(std::chrono::milliseconds timeout) {
    if (closed_) return false;
    bool woken = false;
    if (!coalesce_) return WaitOnce(DDS_MSECS(timeout.count()), &woken);
    // Samples left from the last take: no wake-up to coalesce.
    if (WaitOnce(0, &woken)) return true;
    if (woken || closed_ || !WaitOnce(DDS_MSECS(timeout.count()), &woken)) return false;
    const auto now = std::chrono::steady_clock::now();
    if (last_wake_ != std::chrono::steady_clock::time_point{}) {
      const double interval = std::chrono::duration<double>(now - last_wake_).count();
      const double rate = static_cast<double>(taken_since_wake_) / std::max(interval, 1e-6);
      arrival_rate_ = arrival_rate_ == 0 ? rate : 0.5 * arrival_rate_ + 0.5 * rate;
    }
    last_wake_ = now;
    taken_since_wake_ = 0;
    // A reader that filled up (Cyclone rejected a sample: its receive thread then retries that
    // delivery, and the stream crawls) must not linger: writers may have more in flight than it
    // holds. It takes at once for the next second.
    dds_sample_rejected_status_t rejected{};
    if (dds_get_sample_rejected_status(handle_, &rejected) == DDS_RETCODE_OK &&
        rejected.total_count_change > 0)
      no_linger_until_ = now + std::chrono::seconds(1);
    const double linger = std::min(coalesce_target_ / std::max(arrival_rate_, 1.0), 1e-3);
    if (now >= no_linger_until_ && arrival_rate_ * linger >= 2)
      std::this_thread::sleep_for(std::chrono::duration<double>(linger));
    return !closed_;
  }

  // Whether Wait() coalesces wake-ups (see the top of this file); on for bulk topics. Call
  // before the first Wait().
  void CoalesceWakeups(bool on) {
    coalesce_ = on;
    if (on) RetainFreedHeap();
  }

  // Ends a Wait() early from any thread (it returns false unless data came too), so a loop that
  // waits for samples also reacts at once to work another thread hands it.
  void Wake() { dds_set_guardcondition(guard_, true); }

  void Close() {
    closed_ = true;
    dds_set_guardcondition(guard_, true);
  }
  bool closed() const { return closed_; }

  // Takes up to max_take samples and calls on_sample(const T&) for each one with data. The
  // reference is to the reader's buffer, reused by the next take: copy what must outlive the
  // call. Returns the count.
  template <typename F>
  size_t Take(F&& on_sample) {
    return TakeWithInfo([&](const T& sample, const dds_sample_info_t&) { on_sample(sample); });
  }

  // As Take, with each sample's info: its publication_handle names the DDS writer that sent it
  // (which a header, written by the sender itself, cannot forge), so a receiver can pin a stream
  // to one writer.
  template <typename F>
  size_t TakeWithInfo(F&& on_sample) {
    const dds_return_t n =
        CheckDds(dds_take(handle_, slots_.samples(), slots_.infos(), slots_.size(), slots_.size()),
                 std::string("taking from ") + topic_name_);
    taken_since_wake_ += static_cast<uint64_t>(n);
    size_t delivered = 0;
    for (dds_return_t i = 0; i < n; ++i) {
      if (!slots_.infos()[i].valid_data) continue;
      on_sample(*static_cast<const T*>(slots_.sample(i)), slots_.infos()[i]);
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

  // As TakeValid, but hands all the accepted samples of one take to on_batch at once, as a span
  // of {sample, seen} (valid during the call; seen: ReadNew() had already shown it), and the
  // rejected ones that ReadNew() had shown to on_rejected_seen(const T&): for a consumer that
  // counts what it receives before handling it.
  struct Taken {
    const T* sample;
    bool seen;
  };
  template <typename F, typename G>
  size_t TakeValidBatch(Validator<T>& validator, F&& on_batch, G&& on_rejected_seen) {
    batch_.clear();
    TakeWithInfo([&](const T& sample, const dds_sample_info_t& info) {
      const bool seen = info.sample_state == DDS_SST_READ;
      if (validator.Accept(sample)) {
        batch_.push_back({&sample, seen});
      } else if (seen) {
        on_rejected_seen(sample);
      }
    });
    if (!batch_.empty()) on_batch(std::span<const Taken>(batch_.data(), batch_.size()));
    return batch_.size();
  }

  // Shows on_sample(const T&) the samples that arrived since the last ReadNew() without taking
  // them (they stay for Take, and keep exerting flow control), from a buffer of its own: it may
  // run on another thread than Wait/Take, while samples of a Take are still in use. For counting
  // what the reader holds.
  template <typename F>
  size_t ReadNew(F&& on_sample) {
    size_t shown = 0;
    for (;;) {
      const dds_return_t n =
          CheckDds(dds_read_mask(handle_, peek_slots_.samples(), peek_slots_.infos(),
                                 peek_slots_.size(), peek_slots_.size(), DDS_NOT_READ_SAMPLE_STATE),
                   std::string("reading from ") + topic_name_);
      for (dds_return_t i = 0; i < n; ++i) {
        if (!peek_slots_.infos()[i].valid_data) continue;
        on_sample(*static_cast<const T*>(peek_slots_.sample(i)));
        ++shown;
      }
      if (n < static_cast<dds_return_t>(peek_slots_.size())) return shown;
    }
  }

  // Calls on_sample(const T&) on Cyclone's receive thread for every sample with data, from now
  // until StopListening() or destruction; samples already waiting are delivered first (on the
  // calling thread). on_sample must be quick (it holds up this domain's receive thread, which
  // also throttles the writers: the flow control still applies) and must not call Wait/Take on
  // this reader; do not use Wait/Take while listening. An exception thrown by on_sample is
  // counted (listener_errors()) and the sample dropped, since it cannot cross Cyclone's thread.
  void Listen(std::function<void(const T&)> on_sample) {
    StopListening();
    {
      std::lock_guard lock(listen_mutex_);
      on_listen_ = std::move(on_sample);
    }
    dds_listener_t* listener = dds_create_listener(this);
    dds_lset_data_available(listener, &Reader::OnDataAvailable);
    const dds_return_t rc = dds_set_listener(handle_, listener);
    dds_delete_listener(listener);
    CheckDds(rc, std::string("setting listener on ") + topic_name_);
    listening_ = true;
    Drain();
  }

  // As Listen, but only samples the validator accepts reach on_sample. The validator is used
  // on the receive thread until StopListening(); keep it alive and leave it alone meanwhile.
  void ListenValid(Validator<T>& validator, std::function<void(const T&)> on_sample) {
    Listen([&validator, f = std::move(on_sample)](const T& sample) {
      if (validator.Accept(sample)) f(sample);
    });
  }

  // Returns once no on_sample call is running any more (Cyclone waits for it), so it must not be
  // called from on_sample itself.
  void StopListening() {
    if (!listening_) return;
    dds_set_listener(handle_, nullptr);
    listening_ = false;
    std::lock_guard lock(listen_mutex_);
    on_listen_ = nullptr;
  }

  uint64_t listener_errors() const { return listener_errors_.load(); }

  int MatchedWriters() const {
    dds_subscription_matched_status_t status{};
    CheckDds(dds_get_subscription_matched_status(handle_, &status), "subscription status");
    return static_cast<int>(status.current_count);
  }

  // Whether the writer of that publication handle (a sample info's) is still matched.
  bool WriterMatched(dds_instance_handle_t writer) const {
    if (writer == 0) return false;
    dds_builtintopic_endpoint_t* e = dds_get_matched_publication_data(handle_, writer);
    if (e == nullptr) return false;
    dds_builtintopic_free_endpoint(e);
    return true;
  }

  dds_entity_t handle() const { return handle_; }

 private:
  static void OnDataAvailable(dds_entity_t, void* arg) { static_cast<Reader*>(arg)->Drain(); }

  // One waitset wait: true when the read condition triggered (and Close() was not called);
  // *woken when it consumed a Wake().
  bool WaitOnce(dds_duration_t timeout, bool* woken) {
    dds_attach_t triggered[2];
    const dds_return_t n = CheckDds(dds_waitset_wait(waitset_, triggered, 2, timeout),
                                    std::string("waiting on ") + topic_name_);
    bool data = false;
    for (dds_return_t i = 0; i < n; ++i) {
      if (triggered[i] == 0) data = true;
      if (triggered[i] == 1 && !closed_) {
        dds_take_guardcondition(guard_, woken);  // a Wake() is consumed by the wait it ended
      }
    }
    return data && !closed_;
  }

  // Takes until nothing is left: a DATA_AVAILABLE listener is not called again for samples
  // that were already there, so stopping early could leave some waiting for the next arrival.
  void Drain() {
    std::lock_guard lock(listen_mutex_);
    if (!on_listen_) return;
    const uint32_t max = listen_slots_.size();
    for (;;) {
      const dds_return_t n =
          dds_take(handle_, listen_slots_.samples(), listen_slots_.infos(), max, max);
      if (n <= 0) return;  // an error here has nobody to go to; the next arrival retries
      for (dds_return_t i = 0; i < n; ++i) {
        if (!listen_slots_.infos()[i].valid_data) continue;
        try {
          on_listen_(*static_cast<const T*>(listen_slots_.sample(i)));
        } catch (...) {
          ++listener_errors_;
        }
      }
      if (static_cast<uint32_t>(n) < max) return;
    }
  }

  const char* topic_name_;
  dds_entity_t handle_ = 0;
  dds_entity_t waitset_ = 0;
  dds_entity_t condition_ = 0;
  dds_entity_t guard_ = 0;
  // Coalesced wake-ups: the samples a quarter of the resource limit holds (at most 64), the time
  // of the last wake-up, what was taken since, and the arrival rate (samples/s) estimated so.
  bool coalesce_;
  double coalesce_target_;
  std::chrono::steady_clock::time_point last_wake_{};
  uint64_t taken_since_wake_ = 0;
  double arrival_rate_ = 0;
  std::chrono::steady_clock::time_point no_linger_until_{};
  detail::SampleSlots slots_;       // Take()
  std::vector<Taken> batch_;        // TakeValidBatch(): into slots_
  detail::SampleSlots peek_slots_;  // ReadNew()
  std::atomic<bool> closed_{false};
  // Listen(): the callback and its own samples, used by one thread at a time (listen_mutex_).
  detail::SampleSlots listen_slots_;
  std::mutex listen_mutex_;
  std::function<void(const T&)> on_listen_;
  bool listening_ = false;
  std::atomic<uint64_t> listener_errors_{0};
};

}  // namespace apprentice::dds
