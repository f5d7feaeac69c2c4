// The learner's side of the replay server's sampling protocol (proto/sampling.idl):
// SampleRequest out, SampleReply back, with PREFETCH so the training thread rarely waits on the
// network.
//
// A background thread keeps up to `prefetch` requests outstanding (in flight or answered and
// waiting to be taken). Each request carries a request id; replies addressed to another
// requester, to an old request or to a request of an earlier spec are ignored. A NOT_READY reply
// (the rate limiter or an empty table) frees the slot and the request is sent again; a request
// whose reply does not come within timeout_ms + reply_grace is given up as lost and sent again
// (the server may have restarted or not have been discovered yet). No request is sent while the
// request topic has no matched reader. BAD_REQUEST is sticky: Next() reports it with the
// server's message, because the same request would fail again.
//
// Trust without DDS Security (README, Security): a reply is taken only from the replay server
// (options.replay_id) and, of the writers claiming its id, the one first heard from (a new one
// only as a restarted server: newer start, the old writer gone; core/dds/writer_pin.h). A
// reply to a request id this client never sent is counted (unsolicited); neither is ever fatal.
//
// Thread-safety: Next(), Reconfigure(), Close() and the accessors may be called from any one
// consumer thread; the background thread owns the DDS reader and request writer.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "core/dds/node.h"
#include "core/dds/reader.h"
#include "core/replay/sample_batch.h"

namespace apprentice::learner {

struct SampleSpec {
  std::string table = "prioritized";
  uint32_t batch_size = 256;
  uint32_t sequence_length = 2;  // n + 1 observation rows
  float min_demo_fraction = 0.0f;
  uint32_t timeout_ms = 1000;  // how long the server may hold the request
};

struct SampleClientOptions {
  uint32_t obs_dim = 0;  // replies of other dimensions are rejected
  uint32_t act_dim = 0;
  int prefetch = 2;  // outstanding requests, 1..8
  std::chrono::milliseconds reply_grace{2000};
  std::string replay_id;  // the replay server's sender id ("": any)
  // The DDS partitions of requests and replies (empty: the run's): a replay shard's
  // (core/replay/shards.h). ShardedSampleClient makes one client per shard.
  std::vector<std::string> partitions;
};

struct SampleClientCounters {
  uint64_t requests = 0;   // requests written
  uint64_t ok = 0;         // batches received
  uint64_t not_ready = 0;  // NOT_READY replies (rate limiter, table filling)
  uint64_t lost = 0;       // requests given up after timeout_ms + grace
  uint64_t ignored = 0;    // replies to unknown or superseded requests
  uint64_t rejected = 0;   // malformed replies (validation)
  uint64_t shutting_down = 0;
  uint64_t bad_requests = 0;  // BAD_REQUEST replies (fatal only kBadRequestsToFail in a row)
  uint64_t replies_seen = 0;  // every reply on the topic (any requester)
  uint64_t unsolicited = 0;   // replies to request ids this client never sent
  uint64_t foreign = 0;       // replies from another sender or writer than the replay server
  uint64_t in_flight = 0;     // now: requests awaiting a reply
  uint64_t ready = 0;         // now: batches waiting to be taken
  int matched_servers = 0;    // now: readers matched on the request topic
};

enum class NextStatus { kOk, kTimeout, kBadRequest, kClosed };

// A replay server that cannot serve the learner's requests (a table or dims mismatch) answers
// every one with BAD_REQUEST; one BAD_REQUEST among good replies is a stray or forged sample and
// is counted, not fatal. Next() reports kBadRequest after this many in a row.
inline constexpr int kBadRequestsToFail = 3;

class SampleClient {
 public:
  SampleClient(dds::Node& node, SampleClientOptions options, SampleSpec spec);
  ~SampleClient();
  SampleClient(const SampleClient&) = delete;
  SampleClient& operator=(const SampleClient&) = delete;

  // Waits up to timeout for the next batch of `stream` and swaps it into *out (out's old buffers
  // are recycled). kBadRequest leaves the server's message in *message.
  NextStatus Next(replay::SampleBatch* out, std::chrono::milliseconds timeout,
                  std::string* message = nullptr, int stream = 0);
  // Later requests of `stream` follow spec; batches and requests in flight (of every stream) are
  // dropped. Stream 1 (off until configured) is a second spec served by the same server over
  // the same writer: a replay shard's demonstrations beside its batches (ShardedSampleClient);
  // each stream keeps up to `prefetch` requests outstanding.
  void Reconfigure(const SampleSpec& spec, int stream = 0);
  // Paused: no new requests of that stream go out (those in flight are still taken).
  void Pause(bool paused, int stream = 0);
  // Stops the background thread; Next() then returns kClosed. Idempotent.
  void Close();

  SampleClientCounters counters() const;
  // Total seconds Next() spent waiting for a batch (for the sample wait fraction).
  double wait_seconds() const;
  SampleSpec spec() const;

 private:
  static constexpr int kStreams = 2;
  struct InFlight {
    uint64_t generation;
    int stream;
    std::chrono::steady_clock::time_point deadline;
  };
  void Loop();

  dds::Node& node_;
  SampleClientOptions options_;
  mutable std::mutex mu_;
  std::condition_variable cv_;
  SampleSpec specs_[kStreams];
  uint64_t generation_ = 0;
  std::map<uint64_t, InFlight> in_flight_;  // request id → request
  std::deque<replay::SampleBatch> ready_[kStreams];
  std::deque<replay::SampleBatch> free_;
  std::string bad_request_;
  int consecutive_bad_requests_ = 0;
  SampleClientCounters counters_;
  double wait_s_ = 0;
  uint64_t next_request_id_ = 1;
  uint64_t first_request_id_ = 1;
  std::atomic<bool> closed_{false};
  bool paused_[kStreams] = {false, true};  // under mu_; stream 1 until configured
  // The loop's reply reader while it runs (under mu_): a slot freed by Next() wakes the loop's
  // wait so the next request goes out at once, not when the wait times out.
  dds::Reader<dds::SampleReply>* loop_reader_ = nullptr;
  std::thread thread_;
};

const char* NextStatusName(NextStatus status);

}  // namespace apprentice::learner
