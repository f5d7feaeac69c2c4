// The replay server's DDS edge: trajectory chunks in, sample requests answered, priority
// updates applied, stats out. Tables stay DDS-free; conversion between DDS samples and table
// calls happens here, once.
//
// Threads (started by Start(), joined by Stop()): one per input topic — chunks, sample
// requests, priority updates —, serve_threads that answer sample requests, one for stats
// (about 1 Hz), and in a sharded run one that exchanges rate-limiter counts with the peer shards.
// Every received sample is validated (core/dds/validation.h: run id, sequence, content) and rejects
// are counted per reason; tables validate chunk content again against their own dims. Every sample
// request gets a reply: OK, NOT_READY (timeout), BAD_REQUEST or SHUTTING_DOWN — never silence. The
// request thread validates and queues requests; the serving threads draw the batches in parallel
// (tables sample under a shared lock, table.h) and write the replies through one writer (the
// learner pins the replay's writer), so a request never waits behind another one's rate-limiter
// wait (at most min(timeout_ms, max_request_wait)) or its copy. Replies may leave out of request
// order; requesters match them by request_id.
//
// Thread-safety: Start/Stop/Checkpoint from one controlling thread; Checkpoint() may run while
// the service threads work (tables lock only for their copy).
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "core/common/config.h"
#include "core/common/persistent_counters.h"
#include "core/dds/node.h"
#include "core/dds/validation.h"
#include "core/dds/writer.h"
#include "replay_server/checkpoint.h"
#include "replay_server/table.h"

namespace apprentice::replay {

struct ReplayServiceConfig {
  uint32_t obs_dim = 0;
  uint32_t act_dim = 0;
  std::string task;                  // for messages only
  std::string demos_path;            // "" = no demonstrations
  int demo_episodes = 0;             // seed with the file's first N episodes (0: all)
  std::vector<TableOptions> tables;  // "prioritized" and/or "uniform"
  std::chrono::milliseconds max_request_wait{1000};
  // Sample requests are served only for this sender id (dds.learner_id; "": anyone): without
  // DDS Security anyone else could read the replay and loosen the rate limiter.
  std::string learner_id;
  std::string checkpoint_path;       // "" = no checkpoints
  double checkpoint_every_s = 30.0;  // ≤ 0: only on signal/command
  // Set by --resume: steps the previous server process inserted after its last checkpoint (as
  // its insert tally, "<checkpoint_path>.tally", shows) are counted as lost at Start().
  bool resumed = false;
  // Trajectory chunks the DDS reader may hold while the rate limiter holds inserts back. Small,
  // so that backpressure reaches the actors at once and the updates-per-env-step ratio holds
  // (with DDS's default 512 an actor ran ~700 chunks ahead of the learner).
  int chunk_backlog = 32;
  // Threads drawing sample batches in parallel (≥ 1), and the requests queued for them before
  // the request thread stops taking more (the rest wait in the DDS reader).
  int serve_threads = 2;
  size_t max_queued_requests = 64;
  // Shards (replay.shards > 1): this server's shard and the run's count. The tables' rate limiters
  // then hold for the run: every shard publishes its counts (apprentice_replay_limiter, every
  // limiter_period) and adds its peers' (rate_limiter.h, "Shards"). Peers' counts are taken only
  // from the sender ids <replay_id>-<k> (replay_id "": from any sender claiming the shard; either
  // way each shard's first writer is pinned).
  int shard = 0;
  int shards = 1;
  std::string replay_id;
  std::chrono::milliseconds limiter_period{20};
  // Admissions past the fill-up wait until every peer's counts were heard once, or this long.
  std::chrono::milliseconds peer_grace{5000};
};

// Reads the `replay` section (see replay_server/README.md for the keys). Error(kConfig).
ReplayServiceConfig ReplayServiceConfigFrom(const Config& config);

class ReplayService {
 public:
  // Builds the tables (loading demos into each). Error on bad options or demos.
  ReplayService(dds::Node& node, ReplayServiceConfig config);
  ~ReplayService();
  ReplayService(const ReplayService&) = delete;
  ReplayService& operator=(const ReplayService&) = delete;

  void Start();
  // Closes the tables (waiters get SHUTTING_DOWN), stops and joins the threads. Idempotent.
  void Stop();

  // Writes a checkpoint to config.checkpoint_path: what changed since the last one (the first of
  // this process: everything; replay_server/checkpoint.h). Error(kIo) when it cannot be written;
  // the next one is then full.
  void WriteCheckpointNow();
  // Replaces the tables' contents from the checkpoint file (before Start()).
  void RestoreFrom(const std::string& path);

  Table* table(const std::string& name);
  const dds::RejectCounters& dds_rejects() const { return dds_rejects_; }
  uint64_t replies_sent() const { return replies_sent_.load(); }

 private:
  void ChunkLoop();
  void HandleChunk(const dds::TrajectoryChunk& chunk);  // into every table
  void RequestLoop();
  void ServeLoop();
  // One reply for req, drawn into *batch (the calling thread's) and written under writer_mu_.
  void Serve(const dds::SampleRequest& req, const std::string& bad_message, SampleBatch* batch);
  void PriorityLoop();
  void StatsLoop();
  void LimiterLoop();  // shards > 1 with a rate-limited table only

  dds::Node& node_;
  ReplayServiceConfig config_;
  std::vector<std::unique_ptr<Table>> tables_;
  std::unique_ptr<CheckpointStore> checkpoints_;
  // With checkpoints: each table's total inserts, in "<checkpoint_path>.tally" (outlives the
  // process).
  std::unique_ptr<PersistentCounters> tally_;
  dds::RejectCounters dds_rejects_;
  std::atomic<bool> running_{false};
  std::atomic<uint64_t> replies_sent_{0};
  std::vector<std::thread> threads_;
  // Requests the request thread accepted, for the serving threads. A request with batch_size 0
  // is a malformed one (bad_message says why), answered BAD_REQUEST.
  struct QueuedRequest {
    dds::SampleRequest request;
    std::string bad_message;
  };
  std::mutex queue_mu_;
  std::condition_variable queue_cv_;  // a request was queued, a slot freed, or Stop()
  std::deque<QueuedRequest> queue_;
  bool requests_done_ = false;  // the request thread has ended: serving threads drain and end
  std::mutex writer_mu_;        // one reply writer (dds::Writer is single-threaded)
  std::unique_ptr<dds::Writer<dds::SampleReply>> reply_writer_;
  std::atomic<uint64_t> defer_ms_{0};  // time the limiter thread held inserts back (fairness)
};

}  // namespace apprentice::replay
