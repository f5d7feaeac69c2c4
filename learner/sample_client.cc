#include "learner/sample_client.h"

#include <spdlog/spdlog.h>

#include <algorithm>

#include "core/common/error.h"
#include "core/dds/reader.h"
#include "core/dds/sequence.h"
#include "core/dds/validation.h"
#include "core/dds/writer.h"
#include "core/dds/writer_pin.h"

namespace apprentice::learner {
namespace {

using Clock = std::chrono::steady_clock;

template <typename Seq, typename T>
void CopyInto(const Seq& seq, std::vector<T>& out) {
  const auto view = dds::View(seq);
  out.assign(view.begin(), view.end());
}

void CopyReply(const dds::SampleReply& r, replay::SampleBatch& b) {
  b.batch_size = r.batch_size;
  b.sequence_length = r.sequence_length;
  b.obs_dim = r.obs_dim;
  b.act_dim = r.act_dim;
  CopyInto(r.keys, b.keys);
  CopyInto(r.probabilities, b.probabilities);
  CopyInto(r.importance_weights, b.importance_weights);
  CopyInto(r.is_demo, b.is_demo);
  CopyInto(r.lengths, b.lengths);
  CopyInto(r.policy_versions, b.policy_versions);
  CopyInto(r.observations, b.observations);
  CopyInto(r.actions, b.actions);
  CopyInto(r.rewards, b.rewards);
  CopyInto(r.dense_rewards, b.dense_rewards);
  CopyInto(r.behaviour_log_probs, b.behaviour_log_probs);
  CopyInto(r.step_flags, b.step_flags);
}

}  // namespace

const char* NextStatusName(NextStatus status) {
  switch (status) {
    case NextStatus::kOk:
      return "ok";
    case NextStatus::kTimeout:
      return "timeout";
    case NextStatus::kBadRequest:
      return "bad request";
    case NextStatus::kClosed:
      return "closed";
  }
  return "?";
}

SampleClient::SampleClient(dds::Node& node, SampleClientOptions options, SampleSpec spec)
    : node_(node), options_(options) {
  specs_[0] = std::move(spec);
  if (options_.prefetch < 1 || options_.prefetch > 8)
    throw Error(ErrorCode::kInvalidArgument, "sample client: prefetch must be in [1, 8]");
  // Request ids start from the clock so a restarted learner's ids never collide with replies
  // still addressed to its previous incarnation.
  next_request_id_ = first_request_id_ = static_cast<uint64_t>(dds::NowNs());
  thread_ = std::thread([this] { Loop(); });
}

SampleClient::~SampleClient() { Close(); }

void SampleClient::Close() {
  {
    std::lock_guard lock(mu_);
    closed_ = true;
    if (loop_reader_ != nullptr) loop_reader_->Wake();
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

SampleClientCounters SampleClient::counters() const {
  std::lock_guard lock(mu_);
  SampleClientCounters c = counters_;
  c.in_flight = in_flight_.size();
  c.ready = ready_[0].size() + ready_[1].size();
  return c;
}

double SampleClient::wait_seconds() const {
  std::lock_guard lock(mu_);
  return wait_s_;
}

SampleSpec SampleClient::spec() const {
  std::lock_guard lock(mu_);
  return specs_[0];
}

void SampleClient::Reconfigure(const SampleSpec& spec, int stream) {
  if (stream < 0 || stream >= kStreams)
    throw Error(ErrorCode::kInvalidArgument, "sample client: no such stream");
  std::lock_guard lock(mu_);
  specs_[stream] = spec;
  ++generation_;
  in_flight_.clear();  // their replies will be ignored
  if (loop_reader_ != nullptr) loop_reader_->Wake();
  for (auto& ready : ready_) {
    while (!ready.empty()) {
      free_.push_back(std::move(ready.front()));
      ready.pop_front();
    }
  }
  bad_request_.clear();
  consecutive_bad_requests_ = 0;
}

void SampleClient::Pause(bool paused, int stream) {
  if (stream < 0 || stream >= kStreams)
    throw Error(ErrorCode::kInvalidArgument, "sample client: no such stream");
  std::lock_guard lock(mu_);
  paused_[stream] = paused;
  if (loop_reader_ != nullptr) loop_reader_->Wake();
}

NextStatus SampleClient::Next(replay::SampleBatch* out, std::chrono::milliseconds timeout,
                              std::string* message, int stream) {
  if (stream < 0 || stream >= kStreams)
    throw Error(ErrorCode::kInvalidArgument, "sample client: no such stream");
  const auto start = Clock::now();
  std::unique_lock lock(mu_);
  auto& ready_ = this->ready_[stream];
  cv_.wait_for(lock, timeout, [&] { return closed_ || !ready_.empty() || !bad_request_.empty(); });
  wait_s_ += std::chrono::duration<double>(Clock::now() - start).count();
  if (!ready_.empty()) {
    std::swap(*out, ready_.front());
    free_.push_back(std::move(ready_.front()));
    ready_.pop_front();
    if (loop_reader_ != nullptr) loop_reader_->Wake();  // a slot is free: send the next request now
    return NextStatus::kOk;
  }
  if (!bad_request_.empty()) {
    if (message != nullptr) *message = bad_request_;
    return NextStatus::kBadRequest;
  }
  return closed_ ? NextStatus::kClosed : NextStatus::kTimeout;
}

void SampleClient::Loop() {
  dds::QosOptions qos;
  qos.partitions = options_.partitions;
  dds::Writer<dds::SampleRequest> writer(node_, dds::TopicTraits<dds::SampleRequest>::kName,
                                         dds::TopicTraits<dds::SampleRequest>::kKind, qos);
  dds::Reader<dds::SampleReply> reader(node_, dds::TopicTraits<dds::SampleReply>::kName,
                                       dds::TopicTraits<dds::SampleReply>::kKind, qos);
  dds::ValidationLimits limits;
  limits.obs_dim = options_.obs_dim;
  limits.act_dim = options_.act_dim;
  dds::Validator<dds::SampleReply> validator(node_.run_id(), limits, nullptr);
  const std::string me = node_.sender_id();
  dds::WriterPin pin(options_.replay_id);
  // Dropped replies are logged at most every 10 s (their counts are in the learner's stats).
  auto next_log = Clock::now();
  uint64_t dropped = 0;
  auto log_reject = [&](const std::string& why) {
    ++dropped;
    if (Clock::now() < next_log) return;
    spdlog::warn("dropped {} sample replies, last: {}", dropped, why);
    dropped = 0;
    next_log = Clock::now() + std::chrono::seconds(10);
  };
  {
    std::lock_guard lock(mu_);
    loop_reader_ = &reader;
  }
  while (!closed_) {
    // 1. Give up on requests whose replies are overdue; send requests for free slots.
    {
      std::unique_lock lock(mu_);
      const auto now = Clock::now();
      for (auto it = in_flight_.begin(); it != in_flight_.end();) {
        if (now >= it->second.deadline) {
          ++counters_.lost;
          it = in_flight_.erase(it);
        } else {
          ++it;
        }
      }
      const int matched = writer.MatchedReaders();
      counters_.matched_servers = matched;
      const bool server_there = matched > 0;
      for (int stream = 0; stream < kStreams; ++stream) {
        auto outstanding = [&] {
          size_t n = ready_[stream].size();
          for (const auto& [id, f] : in_flight_) n += f.stream == stream ? 1 : 0;
          return static_cast<int>(n);
        };
        bool sent_all = true;
        while (server_there && !paused_[stream] && bad_request_.empty() &&
               outstanding() < options_.prefetch) {
          // Read under the lock on every pass: a Reconfigure() during the last write changed it.
          const SampleSpec spec = specs_[stream];
          dds::SampleRequest req{};
          req.request_id = next_request_id_++;
          dds::SetString(req.table, spec.table);
          req.batch_size = spec.batch_size;
          req.sequence_length = spec.sequence_length;
          req.timeout_ms = spec.timeout_ms;
          req.min_demo_fraction = spec.min_demo_fraction;
          in_flight_[req.request_id] =
              InFlight{generation_, stream,
                       now + std::chrono::milliseconds(spec.timeout_ms) + options_.reply_grace};
          ++counters_.requests;
          lock.unlock();  // a write may block on flow control: never under the lock
          const dds::WriteResult wr = writer.Write(req);
          lock.lock();
          if (wr != dds::WriteResult::kOk) {
            in_flight_.erase(req.request_id);
            sent_all = false;
            break;
          }
        }
        if (!sent_all) break;
      }
    }
    // 2. Take replies addressed to us.
    if (!reader.Wait(std::chrono::milliseconds(20))) continue;
    bool backoff = false;
    reader.TakeWithInfo([&](const dds::SampleReply& r, const dds_sample_info_t& info) {
      {
        std::lock_guard lock(mu_);
        ++counters_.replies_seen;
      }
      if (dds::GetString(r.requester_id) != me) return;
      {
        std::lock_guard lock(mu_);
        if (r.request_id < first_request_id_ || r.request_id >= next_request_id_) {
          ++counters_.unsolicited;
          log_reject("a reply to request " + std::to_string(r.request_id) +
                     ", which this learner never sent");
          return;
        }
      }
      // Sender and writer before validation: a forged header must not advance the server's
      // sequence numbers.
      if (auto bad = pin.Check(r.header, info.publication_handle,
                               [&] { return reader.WriterMatched(pin.writer()); })) {
        std::lock_guard lock(mu_);
        ++counters_.foreign;
        log_reject(bad->detail);
        return;
      }
      if (!validator.Accept(r)) {
        std::lock_guard lock(mu_);
        ++counters_.rejected;
        in_flight_.erase(r.request_id);  // re-requested on the next pass
        if (validator.last_rejection())
          log_reject("malformed: " + validator.last_rejection()->detail);
        return;
      }
      pin.Adopt(r.header, info.publication_handle);
      std::unique_lock lock(mu_);
      const auto it = in_flight_.find(r.request_id);
      if (it == in_flight_.end() || it->second.generation != generation_) {
        ++counters_.ignored;
        return;
      }
      const int stream = it->second.stream;
      in_flight_.erase(it);
      switch (r.status) {
        case apprentice_msg_SAMPLE_OK: {
          replay::SampleBatch batch;
          if (!free_.empty()) {
            batch = std::move(free_.front());
            free_.pop_front();
          }
          const uint64_t generation = generation_;
          lock.unlock();  // the copy (hundreds of kB) runs outside the lock
          CopyReply(r, batch);
          lock.lock();
          if (generation != generation_) {  // reconfigured meanwhile
            ++counters_.ignored;
            free_.push_back(std::move(batch));
            break;
          }
          ++counters_.ok;
          consecutive_bad_requests_ = 0;
          ready_[stream].push_back(std::move(batch));
          cv_.notify_all();
          break;
        }
        case apprentice_msg_SAMPLE_NOT_READY:
          ++counters_.not_ready;
          consecutive_bad_requests_ = 0;
          break;
        case apprentice_msg_SAMPLE_SHUTTING_DOWN:
          ++counters_.shutting_down;
          backoff = true;  // the server answers at once while it stops: do not spin
          break;
        default: {
          ++counters_.bad_requests;
          std::string message(dds::GetString(r.message));
          if (message.empty()) message = "bad sample request";
          if (++consecutive_bad_requests_ >= kBadRequestsToFail) {
            bad_request_ = message;
            cv_.notify_all();
          } else {
            spdlog::warn("sample request {} refused ({}): counted; fatal after {} in a row",
                         r.request_id, message, kBadRequestsToFail);
          }
          break;
        }
      }
    });
    if (backoff) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  std::lock_guard lock(mu_);
  loop_reader_ = nullptr;  // the reader dies with this scope: Next() must not wake it afterwards
}

}  // namespace apprentice::learner
