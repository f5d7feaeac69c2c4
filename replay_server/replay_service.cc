#include "replay_server/replay_service.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <thread>

#include "core/common/error.h"
#include "core/common/logging.h"
#include "core/dds/chunk_view.h"
#include "core/dds/reader.h"
#include "core/dds/reject_log.h"
#include "core/dds/sequence.h"
#include "core/dds/writer.h"
#include "core/dds/writer_pin.h"
#include "core/demos/reader.h"
#include "core/envs/registry.h"
#include "core/replay/shards.h"
#include "core/runtime/config_check.h"
#include "replay_server/checkpoint.h"
#include "replay_server/shard_fairness.h"

namespace apprentice::replay {
namespace {

using std::chrono::milliseconds;

// seed: the table's default sampling seed (derived from run.seed, so seeds vary replay too).
TableOptions TableOptionsFrom(const Config& c, const std::string& name, uint32_t od, uint32_t ad,
                              uint64_t seed) {
  TableOptions o;
  o.name = name;
  o.selector = name == "uniform" ? "uniform" : "prioritized";
  o.obs_dim = od;
  o.act_dim = ad;
  o.capacity =
      c.Get<uint64_t>("capacity", o.capacity, {"agent steps kept (FIFO eviction; demos extra)", 1});
  o.alpha = c.Get<double>("alpha", o.alpha, {"PER exponent α (0: uniform)", 0, 1});
  o.beta0 = c.Get<double>("beta0", o.beta0,
                          {"importance-weight exponent β at the start (annealed to 1)", 0, 1});
  o.beta_anneal_batches = c.Get<uint64_t>("beta_anneal_batches", o.beta_anneal_batches,
                                          {"batches over which β rises linearly to 1"});
  o.max_priority =
      c.Get<double>("max_priority", o.max_priority,
                    {"largest priority an update may set (larger ones are counted and dropped)"});
  o.initial_priority = c.Get<double>("initial_priority", o.initial_priority,
                                     {"priority of a new step before the learner updates it", 0});
  o.demo_bonus =
      c.Get<double>("demo_bonus", o.demo_bonus, {"ε_D added to demonstration priorities", 0});
  o.max_chunk_steps = c.Get<uint32_t>("max_chunk_steps", o.max_chunk_steps,
                                      {"longest accepted trajectory chunk (steps)", 1});
  o.max_batch_size = c.Get<uint32_t>("max_batch_size", o.max_batch_size,
                                     {"largest sample request (sequences)", 1});
  o.max_sequence_length = c.Get<uint32_t>("max_sequence_length", o.max_sequence_length,
                                          {"longest sampled sequence (n-step + 1 rows)", 1});
  o.accept_evaluation_chunks =
      c.Get<bool>("accept_evaluation_chunks", false, {"also store the evaluator's episodes"});
  o.rate_limiter.samples_per_insert = c.Get<double>(
      "samples_per_insert", 0.0, {"rate limiter: sampled sequences per inserted step (0: off)", 0});
  o.rate_limiter.min_size_to_sample =
      c.Get<uint64_t>("min_size_to_sample", 1000, {"agent steps stored before sampling starts"});
  o.rate_limiter.error_buffer = c.Get<double>(
      "error_buffer", 0.0, {"rate limiter slack in samples before inserts or samples wait", 0});
  o.seed = c.Get<uint64_t>("seed", seed, {"sampling seed (default: derived from run.seed)"});
  return o;
}

// A sample from the writer `pin` holds (or may take over), then valid: the pin moves only for a
// valid sample, so a malformed one never takes it. Rejects are counted by reason.
template <typename T>
bool AcceptPinned(dds::WriterPin& pin, dds::Validator<T>& validator, dds::Reader<T>& reader,
                  const T& s, const dds_sample_info_t& info, dds::RejectCounters& rejects) {
  if (auto r = pin.Check(s.header, info.publication_handle,
                         [&] { return reader.WriterMatched(pin.writer()); })) {
    rejects.Add(r->reason);
    return false;
  }
  if (!validator.Accept(s)) return false;
  pin.Adopt(s.header, info.publication_handle);
  return true;
}

dds::ValidationLimits Limits(const ReplayServiceConfig& c) {
  dds::ValidationLimits l;
  l.obs_dim = c.obs_dim;
  l.act_dim = c.act_dim;
  uint32_t chunk = 1;
  for (const auto& t : c.tables) chunk = std::max(chunk, t.max_chunk_steps);
  l.max_chunk_steps = chunk;
  return l;
}

apprentice_msg_SampleStatus WireStatus(Status s) {
  switch (s) {
    case Status::kOk:
      return apprentice_msg_SAMPLE_OK;
    case Status::kNotReady:
      return apprentice_msg_SAMPLE_NOT_READY;
    case Status::kClosed:
      return apprentice_msg_SAMPLE_SHUTTING_DOWN;
    default:
      return apprentice_msg_SAMPLE_BAD_REQUEST;
  }
}

}  // namespace

ReplayServiceConfig ReplayServiceConfigFrom(const Config& config) {
  const Config r = config.Section("replay");
  ReplayServiceConfig c;
  // Dimensions: the task's (task.name through the env registry) unless replay.obs_dim/act_dim
  // name them; both given and different is a config error (every chunk would be rejected).
  const std::string task_name =
      config.Get<std::string>("task.name", "", {"task (core/envs/registry.h)"});
  uint32_t task_obs = 0, task_act = 0;
  if (!task_name.empty()) {
    const std::unique_ptr<envs::Env> env = envs::MakeEnv(task_name, config.Section("task"));
    task_obs = static_cast<uint32_t>(env->spec().obs_dim);
    task_act = static_cast<uint32_t>(env->spec().act_dim);
  }
  auto dim = [&](const char* key, uint32_t from_task) {
    if (!r.Has(key)) {
      if (from_task == 0) {
        throw Error(ErrorCode::kConfig, config.source() + ": field 'replay." + key +
                                            "': required when 'task.name' is not set");
      }
      return from_task;
    }
    const uint32_t v =
        r.Get<uint32_t>(key, {"dimension of the stored vectors (default: the task's)", 1});
    if (from_task != 0 && v != from_task) {
      throw Error(ErrorCode::kConfig, config.source() + ": field 'replay." + key +
                                          "': " + std::to_string(v) + " disagrees with task '" +
                                          task_name + "' (" + std::to_string(from_task) + ")");
    }
    return v;
  };
  c.obs_dim = dim("obs_dim", task_obs);
  c.act_dim = dim("act_dim", task_act);
  c.task = r.Get<std::string>("task", task_name, {"task name the demonstrations must carry"});
  // Demonstrations: the run's demos.path, replay.demos overriding it.
  c.demos_path =
      r.Get<std::string>("demos", config.Get<std::string>("demos.path", ""),
                         {"demonstrations to seed the tables with (default: demos.path)"});
  c.demo_episodes = r.Get<int>(
      "demo_episodes", config.Get<int>("demos.episodes", 0),
      {"seed with only the first N episodes of the file (default: demos.episodes; 0: all)", 0});
  // Checkpoint: <run.dir>/checkpoints/replay.ckpt (run.dir defaults to runs/<run.name>);
  // replay.checkpoint.path overrides it, and an explicit "" turns checkpoints off.
  if (r.Has("checkpoint.path")) {
    c.checkpoint_path =
        r.Get<std::string>("checkpoint.path", KeyDoc{"checkpoint file (\"\": none)"});
  } else {
    const std::string run_name = config.Get<std::string>("run.name", "");
    const std::string run_dir =
        config.Get<std::string>("run.dir", run_name.empty() ? "" : "runs/" + run_name);
    if (!run_dir.empty()) c.checkpoint_path = run_dir + "/checkpoints/replay.ckpt";
  }
  c.max_request_wait = milliseconds(r.Get<int64_t>(
      "max_request_wait_ms", 1000, {"cap on how long a sample request may wait", 1}));
  c.learner_id = runtime::ReadDdsTrust(config).learner_id;
  c.checkpoint_every_s =
      r.Get<double>("checkpoint.every_s", 30.0,
                    {"seconds between checkpoints (<= 0: signal, command, exit only)"});
  c.chunk_backlog = r.Get<int>("chunk_backlog", c.chunk_backlog,
                               {"chunks the DDS reader holds while the rate limiter waits", 1});
  c.serve_threads = r.Get<int>("serve_threads", c.serve_threads,
                               {"threads drawing sample batches in parallel", 1, 64});
  c.shards = ReadReplayShards(config);
  const uint64_t run_seed = config.Get<uint64_t>("run.seed", 1);
  for (const char* name : {"prioritized", "uniform"}) {
    const std::string key = std::string("tables.") + name;
    const bool enabled = r.Get<bool>(key + ".enabled", std::string(name) == "prioritized",
                                     {"serve this table (prioritized is on by default)"});
    // A disabled table's fields are still read (and checked), so disabling it keeps the config
    // valid.
    TableOptions table =
        TableOptionsFrom(r.Section(key), name, c.obs_dim, c.act_dim, run_seed ^ Fnv1a64(name));
    table.rate_limiter.shards = static_cast<uint32_t>(c.shards);
    if (enabled) c.tables.push_back(std::move(table));
  }
  return c;
}

ReplayService::ReplayService(dds::Node& node, ReplayServiceConfig config)
    : node_(node), config_(std::move(config)) {
  demos::DemoDataset demos;
  const bool have_demos = !config_.demos_path.empty();
  if (have_demos) {
    demos::ReadOptions ro;
    ro.expected_obs_dim = static_cast<int>(config_.obs_dim);
    ro.expected_act_dim = static_cast<int>(config_.act_dim);
    ro.task_name = config_.task;
    const demos::DemoDataset all = demos::ReadDataset(config_.demos_path, ro);
    demos = demos::FirstEpisodes(all, config_.demo_episodes);
    spdlog::info("loaded {} demonstration steps ({} of the file's {} episodes) from {}",
                 demos.size(), demos.Episodes().size(), all.Episodes().size(), config_.demos_path);
  }
  if (config_.shards < 1 || config_.shards > kMaxReplayShards || config_.shard < 0 ||
      config_.shard >= config_.shards) {
    throw Error(ErrorCode::kConfig, "replay: shard " + std::to_string(config_.shard) + " of " +
                                        std::to_string(config_.shards));
  }
  for (TableOptions o : config_.tables) {
    o.rate_limiter.shards = static_cast<uint32_t>(config_.shards);  // run-wide with shards
    tables_.push_back(std::make_unique<Table>(o, have_demos ? &demos : nullptr));
  }
  if (tables_.empty()) {
    throw Error(ErrorCode::kConfig, "replay: no table enabled (replay.tables.*.enabled)");
  }
  if (config_.serve_threads < 1 || config_.max_queued_requests < 1) {
    throw Error(ErrorCode::kConfig, "replay: serve_threads and max_queued_requests must be >= 1");
  }
}

ReplayService::~ReplayService() { Stop(); }

Table* ReplayService::table(const std::string& name) {
  for (auto& t : tables_) {
    if (t->options().name == name) return t.get();
  }
  return nullptr;
}

void ReplayService::Start() {
  if (running_) return;
  if (!config_.checkpoint_path.empty()) {
    const std::filesystem::path parent =
        std::filesystem::path(config_.checkpoint_path).parent_path();
    std::error_code ec;
    if (!parent.empty()) std::filesystem::create_directories(parent, ec);
    tally_ = std::make_unique<PersistentCounters>(config_.checkpoint_path + ".tally", "APRTALLY",
                                                  tables_.size());
    for (size_t i = 0; i < tables_.size(); ++i) {
      const TableStats st = tables_[i]->Stats();
      const uint64_t restored = st.total_inserts + st.rejected_steps;  // as the tally counts
      const uint64_t before = tally_->previous(i);
      if (config_.resumed && before > restored) {
        tables_[i]->AddLostToRestarts(before - restored);
        spdlog::warn(
            "table '{}': {} steps inserted after the last checkpoint were lost (the previous "
            "server process died); counted as lost_to_restarts",
            tables_[i]->options().name, before - restored);
      }
      tally_->Set(i, restored);
    }
  }
  reply_writer_ = std::make_unique<dds::Writer<dds::SampleReply>>(node_);
  requests_done_ = false;
  running_ = true;
  threads_.emplace_back([this] { ChunkLoop(); });
  threads_.emplace_back([this] { RequestLoop(); });
  for (int i = 0; i < config_.serve_threads; ++i) threads_.emplace_back([this] { ServeLoop(); });
  threads_.emplace_back([this] { PriorityLoop(); });
  threads_.emplace_back([this] { StatsLoop(); });
  bool limited = false;
  for (auto& t : tables_) limited |= t->options().rate_limiter.samples_per_insert > 0.0;
  if (config_.shards > 1 && limited) threads_.emplace_back([this] { LimiterLoop(); });
}

void ReplayService::Stop() {
  for (auto& t : tables_) t->Close();
  running_ = false;
  queue_cv_.notify_all();
  for (auto& t : threads_) {
    if (t.joinable()) t.join();
  }
  threads_.clear();
}

void ReplayService::WriteCheckpointNow() {
  if (config_.checkpoint_path.empty()) return;
  if (!checkpoints_) checkpoints_ = std::make_unique<CheckpointStore>(config_.checkpoint_path);
  std::vector<Table*> tables;
  for (auto& t : tables_) tables.push_back(t.get());
  const auto start = std::chrono::steady_clock::now();
  const CheckpointStore::WriteStats w = checkpoints_->Write(tables);
  spdlog::info("{} checkpoint written to {} in {:.3f} s ({} rows, {:.1f} MB, {} journal files)",
               w.full ? "full" : "incremental", config_.checkpoint_path,
               std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
               w.rows_written, static_cast<double>(w.bytes_written) / 1e6, w.journal_files);
}

void ReplayService::RestoreFrom(const std::string& path) {
  const std::vector<TableState> states = ReadCheckpoint(path);
  for (const TableState& s : states) {
    Table* t = table(s.options.name);
    if (t == nullptr) {
      spdlog::warn("checkpoint {} holds table '{}' that this config does not enable; skipped", path,
                   s.options.name);
      continue;
    }
    t->Restore(s);
    spdlog::info("restored table '{}' ({} steps) from {}", s.options.name, t->Stats().size, path);
  }
}

void ReplayService::ChunkLoop() {
  dds::QosOptions qos;
  qos.stream_max_samples = config_.chunk_backlog;
  // Taken in small groups: what a take holds waits for the rate limiter too, on top of the
  // reader's own backlog.
  dds::Reader<dds::TrajectoryChunk> reader(node_, dds::TopicTraits<dds::TrajectoryChunk>::kName,
                                           dds::TopicTraits<dds::TrajectoryChunk>::kKind, qos,
                                           /*max_take=*/8);
  dds::Validator<dds::TrajectoryChunk> validator(node_.run_id(), Limits(config_), &dds_rejects_);
  // Per table: the training steps received for it (inserted, rejected, in hand, or acknowledged
  // to the actor and waiting in the reader), mirrored into the tally as soon as they are seen, so
  // that a restarted server can count what died with this one (received after the last
  // checkpoint) as lost.
  std::vector<uint64_t> received;
  for (auto& t : tables_) {
    const TableStats st = t->Stats();
    received.push_back(st.total_inserts + st.rejected_steps);
  }
  std::mutex received_mutex;  // add() runs on this thread and on the arrival counter's
  auto add = [&](const dds::TrajectoryChunk& c, int sign) {
    if (!tally_ || c.evaluation) return;
    std::lock_guard lock(received_mutex);
    for (size_t i = 0; i < tables_.size(); ++i) {
      const uint64_t steps = std::min<uint64_t>(c.num_steps, tables_[i]->options().max_chunk_steps);
      received[i] = sign > 0 ? received[i] + steps : received[i] - std::min(received[i], steps);
      tally_->Set(i, received[i]);
    }
  };
  // What waits in the reader (acknowledged to the actors, while the rate limiter holds this
  // thread in an insert) is counted every 20 ms by a thread of its own: without it, a server
  // killed meanwhile would leave those steps uncounted.
  std::thread arrivals;
  if (tally_) {
    arrivals = std::thread([&] {
      while (running_) {
        reader.ReadNew([&](const dds::TrajectoryChunk& c) { add(c, +1); });
        std::this_thread::sleep_for(milliseconds(20));
      }
    });
  }
  while (running_) {
    if (!reader.Wait(milliseconds(100))) continue;
    reader.TakeValidBatch(
        validator,
        [&](std::span<const dds::Reader<dds::TrajectoryChunk>::Taken> batch) {
          for (const auto& t : batch) {
            if (!t.seen) add(*t.sample, +1);
          }
          for (const auto& t : batch) HandleChunk(*t.sample);
        },
        [&](const dds::TrajectoryChunk& rejected) { add(rejected, -1); });
  }
  if (arrivals.joinable()) arrivals.join();
}

void ReplayService::HandleChunk(const dds::TrajectoryChunk& s) {
  const ChunkView view = dds::ViewOf(s);  // points into the loan: no copy before storage
  for (size_t i = 0; i < tables_.size(); ++i) {
    Table* t = tables_[i].get();
    // Wait as long as the rate limiter holds inserts back (Stop() closes the tables, which
    // ends the wait): blocking here fills the chunk reader, and DDS flow control then makes
    // the actors wait. Chunks travel on their own domain (core/dds/node.h), so this stalls
    // nothing else. Nothing is dropped.
    InsertResult r;
    do {
      r = t->Insert(view, std::chrono::minutes(5));
    } while (running_ && r.status == Status::kRejected && r.reason == RejectReason::kRateLimited);
  }
}

void ReplayService::RequestLoop() {
  dds::Reader<dds::SampleRequest> reader(node_);
  dds::ValidationLimits limits = Limits(config_);
  dds::RejectCounters* counters = &dds_rejects_;
  dds::Validator<dds::SampleRequest> validator(node_.run_id(), limits, counters);
  std::vector<QueuedRequest> taken;
  dds::WriterPin pin(config_.learner_id);
  uint64_t foreign = 0, logged = 0;
  auto next_log = std::chrono::steady_clock::now();
  while (running_) {
    if (foreign > logged && std::chrono::steady_clock::now() >= next_log) {  // at most every 10 s
      spdlog::warn(
          "ignored {} sample requests not from the learner '{}' (another sender or writer)",
          foreign - logged, config_.learner_id);
      logged = foreign;
      next_log = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    }
    if (!reader.Wait(milliseconds(100))) continue;
    taken.clear();
    reader.TakeWithInfo([&](const dds::SampleRequest& s, const dds_sample_info_t& info) {
      // Not the learner (or a second writer claiming its id): neither served nor answered.
      if (auto r = pin.Check(s.header, info.publication_handle,
                             [&] { return reader.WriterMatched(pin.writer()); })) {
        counters->Add(r->reason);
        ++foreign;
        return;
      }
      if (validator.Accept(s)) {
        pin.Adopt(s.header, info.publication_handle);
        taken.push_back({s, ""});  // plain struct with bounded strings: safe to copy
      } else if (dds::GetString(s.header.run_id) == node_.run_id() && validator.last_rejection() &&
                 validator.last_rejection()->reason != dds::RejectReason::kDuplicate &&
                 validator.last_rejection()->reason != dds::RejectReason::kOutOfOrder &&
                 validator.last_rejection()->reason != dds::RejectReason::kStaleSender) {
        taken.push_back({s, validator.last_rejection()->detail});
        taken.back().request.batch_size = 0;  // marks "bad request" for Serve()
      }
    });
    for (QueuedRequest& q : taken) {
      std::unique_lock lock(queue_mu_);
      // A full queue holds the rest back here (they wait in the DDS reader); after Stop() they
      // are still queued, and answered SHUTTING_DOWN.
      while (running_ && queue_.size() >= config_.max_queued_requests) {
        queue_cv_.wait_for(lock, milliseconds(100));
      }
      queue_.push_back(std::move(q));
      lock.unlock();
      queue_cv_.notify_one();
    }
  }
  {
    std::lock_guard lock(queue_mu_);
    requests_done_ = true;
  }
  queue_cv_.notify_all();
}

void ReplayService::ServeLoop() {
  SampleBatch batch;  // this thread's: replies borrow from it until written
  while (true) {
    std::unique_lock lock(queue_mu_);
    if (!queue_cv_.wait_for(lock, milliseconds(100),
                            [&] { return !queue_.empty() || requests_done_; })) {
      continue;
    }
    if (queue_.empty()) return;  // requests_done_ and drained
    const QueuedRequest q = std::move(queue_.front());
    queue_.pop_front();
    lock.unlock();
    queue_cv_.notify_all();  // a slot freed for the request thread
    Serve(q.request, q.bad_message, &batch);
  }
}

void ReplayService::Serve(const dds::SampleRequest& req, const std::string& bad_message,
                          SampleBatch* batch) {
  dds::SampleReply reply{};
  reply.request_id = req.request_id;
  dds::SetString(reply.requester_id, dds::GetString(req.header.sender_id));
  const std::string table_name(dds::GetString(req.table));
  dds::SetString(reply.table, table_name);
  reply.obs_dim = config_.obs_dim;
  reply.act_dim = config_.act_dim;
  std::string message;
  Status status = Status::kBadRequest;
  SampleSpec spec;
  spec.batch_size = req.batch_size;
  spec.sequence_length = req.sequence_length;
  spec.min_demo_fraction = req.min_demo_fraction;
  spec.timeout = std::min(milliseconds(req.timeout_ms), config_.max_request_wait);
  if (req.batch_size == 0) {
    message = bad_message.empty() ? "malformed request" : bad_message;
  } else if (Table* t = table(table_name)) {
    status = t->Sample(spec, batch, &message);
  } else {
    message = "no table '" + table_name + "'";
  }
  reply.status = WireStatus(status);
  dds::SetString(reply.message, message);
  if (status == Status::kOk) {
    reply.batch_size = batch->batch_size;
    reply.sequence_length = batch->sequence_length;
    dds::Borrow(reply.keys, batch->keys);
    dds::Borrow(reply.probabilities, batch->probabilities);
    dds::Borrow(reply.importance_weights, batch->importance_weights);
    dds::Borrow(reply.is_demo, batch->is_demo);
    dds::Borrow(reply.lengths, batch->lengths);
    dds::Borrow(reply.policy_versions, batch->policy_versions);
    dds::Borrow(reply.observations, batch->observations);
    dds::Borrow(reply.actions, batch->actions);
    dds::Borrow(reply.rewards, batch->rewards);
    dds::Borrow(reply.dense_rewards, batch->dense_rewards);
    dds::Borrow(reply.behaviour_log_probs, batch->behaviour_log_probs);
    dds::Borrow(reply.step_flags, batch->step_flags);
  }
  std::lock_guard lock(writer_mu_);
  if (reply_writer_->Write(reply) == dds::WriteResult::kOk) ++replies_sent_;
}

void ReplayService::PriorityLoop() {
  dds::Reader<dds::PriorityUpdate> reader(node_);
  dds::Validator<dds::PriorityUpdate> validator(node_.run_id(), Limits(config_), &dds_rejects_);
  dds::WriterPin pin(config_.learner_id);
  uint64_t invalid_priorities = 0, logged = 0;
  auto next_log = std::chrono::steady_clock::now();
  while (running_) {
    // Rejected updates are counted in the stats (<table>.invalid_priority_updates) and logged at
    // most every 10 s.
    if (invalid_priorities > logged && std::chrono::steady_clock::now() >= next_log) {
      spdlog::warn(
          "dropped {} priority updates (unknown keys; non-finite, negative or above max_priority)",
          invalid_priorities - logged);
      logged = invalid_priorities;
      next_log = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    }
    if (!reader.Wait(milliseconds(100))) continue;
    reader.TakeWithInfo([&](const dds::PriorityUpdate& s, const dds_sample_info_t& info) {
      // Only the learner's writer: a forged header must not advance its sequence numbers.
      if (!AcceptPinned(pin, validator, reader, s, info, dds_rejects_)) return;
      if (Table* t = table(std::string(dds::GetString(s.table)))) {
        const UpdateResult r = t->UpdatePriorities(dds::View(s.keys), dds::View(s.priorities));
        invalid_priorities += r.invalid;
      }
    });
  }
}

void ReplayService::StatsLoop() {
  dds::Writer<dds::ReplayStats> writer(node_);
  dds::RejectLog reject_log("samples");
  RateWindow window;
  auto next = std::chrono::steady_clock::now();
  while (running_) {
    next += std::chrono::seconds(1);
    while (running_ && std::chrono::steady_clock::now() < next) {
      std::this_thread::sleep_for(milliseconds(50));
    }
    TableStats total;
    std::vector<TableStats> all;
    for (auto& t : tables_) all.push_back(t->Stats());
    std::vector<std::string> names;
    std::vector<double> values;
    auto extra = [&](std::string n, double v) {
      names.push_back(std::move(n));
      values.push_back(v);
    };
    double weight_sum = 0.0;
    for (const TableStats& s : all) {
      total.size += s.size;
      total.demo_count += s.demo_count;
      total.capacity += s.capacity;
      total.total_inserts += s.total_inserts;
      total.total_samples += s.total_samples;
      total.rate_limiter_waits += s.rate_limiter_waits;
      total.evicted_key_updates += s.evicted_key_updates;
      total.priority_max = std::max(total.priority_max, s.priority_max);
      weight_sum += s.weight_mean * static_cast<double>(s.size);
      for (int r = 0; r < kNumRejectReasons; ++r) total.rejects[r] += s.rejects[r];
      extra(s.name + ".size", static_cast<double>(s.size));
      extra(s.name + ".samples", static_cast<double>(s.total_samples));
      extra(s.name + ".not_ready", static_cast<double>(s.not_ready));
      extra(s.name + ".beta", s.beta);
      extra(s.name + ".stale_dropped", static_cast<double>(s.stale_dropped));
      extra(s.name + ".rate_limiter_wait_s", s.rate_limiter_wait_s);
      extra(s.name + ".invalid_priority_updates", static_cast<double>(s.invalid_priority_updates));
      extra(s.name + ".rejected_steps", static_cast<double>(s.rejected_steps));
      extra(s.name + ".lost_to_restarts", static_cast<double>(s.lost_to_restarts));
      // The table's priority mass Σ p^α: a sharded learner splits its batches by it.
      extra(s.name + ".weight_sum", s.weight_mean * static_cast<double>(s.size));
      extra(s.name + ".demo_weight_sum", s.demo_weight_sum);
      extra(s.name + ".priority_updates", static_cast<double>(s.priority_updates));
      if (config_.shards > 1) {
        // What the run-wide rate limiter counts: this shard's and its peers' (rate_limiter.h).
        extra(s.name + ".run_inserts", static_cast<double>(s.limiter_inserts + s.peer_inserts));
        extra(s.name + ".run_samples", static_cast<double>(s.limiter_samples + s.peer_samples));
      }
    }
    if (config_.shards > 1) extra("limiter.defer_s", static_cast<double>(defer_ms_.load()) / 1e3);
    const RateWindow::Rates rates = window.Update(total, std::chrono::steady_clock::now());
    std::vector<std::string> reject_names;
    std::vector<double> reject_values;
    for (int r = 0; r < kNumRejectReasons; ++r) {
      reject_names.push_back(RejectReasonName(static_cast<RejectReason>(r)));
      reject_values.push_back(static_cast<double>(total.rejects[r]));
    }
    reject_log.Maybe(dds_rejects_);
    for (const auto& [name, count] : dds_rejects_.Snapshot()) {
      reject_names.push_back("dds." + name);
      reject_values.push_back(static_cast<double>(count));
    }
    std::vector<dds::NamedValue> rejects(reject_names.size()), extras(names.size());
    for (size_t i = 0; i < rejects.size(); ++i) {
      dds::SetString(rejects[i].name, reject_names[i]);
      rejects[i].value = reject_values[i];
    }
    for (size_t i = 0; i < extras.size(); ++i) {
      dds::SetString(extras[i].name, names[i]);
      extras[i].value = values[i];
    }
    dds::ReplayStats msg{};
    msg.size = total.size;
    msg.demo_count = total.demo_count;
    msg.capacity = total.capacity;
    msg.total_inserts = total.total_inserts;
    msg.inserts_per_s = rates.inserts_per_s;
    msg.samples_per_s = rates.samples_per_s;
    msg.priority_mean = total.size > 0 ? weight_sum / static_cast<double>(total.size) : 0.0;
    msg.priority_max = total.priority_max;
    msg.rate_limiter_waits = total.rate_limiter_waits;
    msg.evicted_key_updates = total.evicted_key_updates;
    dds::Borrow(msg.rejects, rejects);
    dds::Borrow(msg.extra, extras);
    writer.Write(msg);
  }
}

// Every limiter_period: this shard's counts out, one sample per rate-limited table; the peers'
// in, each shard's newest accepted counts kept, their sums handed to the tables with whether
// this shard should hold its inserts back for a slower waiting peer (shard_fairness.h). A peer
// that stopped keeps its last counts (its steps are still in the union, its samples were taken);
// a restarted one (a new incarnation) replaces them with its restored ones.
void ReplayService::LimiterLoop() {
  const int shards = config_.shards;
  dds::Writer<dds::ReplayLimiterCounts> writer(node_);
  dds::Reader<dds::ReplayLimiterCounts> reader(node_);
  dds::Validator<dds::ReplayLimiterCounts> validator(node_.run_id(), Limits(config_),
                                                     &dds_rejects_);
  std::vector<dds::WriterPin> pins;
  for (int k = 0; k < shards; ++k) {
    pins.emplace_back(config_.replay_id.empty() ? "" : ShardSenderId(config_.replay_id, k, shards));
  }
  struct Limited {
    Table* table;
    std::vector<Table::LimiterCounts> peers;  // shard k's newest counts
    std::vector<bool> heard;                  // shard k's counts arrived at least once
    ShardFairness fairness;
    bool deferring = false;  // the verdict last handed to the table
  };
  std::vector<Limited> limited;
  for (auto& t : tables_) {
    if (t->options().rate_limiter.samples_per_insert > 0.0) {
      limited.push_back({t.get(), std::vector<Table::LimiterCounts>(shards),
                         std::vector<bool>(shards, false),
                         ShardFairness({.shard = config_.shard, .shards = shards})});
      limited.back().heard[config_.shard] = true;
    }
  }
  const auto t0 = std::chrono::steady_clock::now();
  auto seconds = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  // The peers' sums, the fairness verdict and whether every peer has been heard (or had
  // peer_grace to be) to the table; its waiters wake on a change.
  auto hand_over = [&](Limited& l, double now) {
    Table::LimiterCounts sum;
    for (const Table::LimiterCounts& c : l.peers) {
      sum.inserts += c.inserts;
      sum.samples += c.samples;
    }
    const bool known = now >= std::chrono::duration<double>(config_.peer_grace).count() ||
                       std::all_of(l.heard.begin(), l.heard.end(), [](bool h) { return h; });
    l.deferring = l.fairness.Defer(now);
    l.table->SetPeerCounts(sum, l.deferring, known);
  };
  auto next_publish = std::chrono::steady_clock::now();
  auto last_publish = next_publish;
  while (running_) {
    if (std::chrono::steady_clock::now() >= next_publish) {
      const auto tick = std::chrono::steady_clock::now();
      bool held = false;  // since the last tick this shard held inserts back while some waited
      for (Limited& l : limited) {
        const Table::LimiterCounts own = l.table->OwnLimiterCounts();
        held |= l.deferring && own.waiting_inserts > 0;
        dds::ReplayLimiterCounts msg{};
        msg.shard = static_cast<uint32_t>(config_.shard);
        msg.shards = static_cast<uint32_t>(shards);
        dds::SetString(msg.table, l.table->options().name);
        msg.inserts = own.inserts;
        msg.samples = own.samples;
        msg.waiting_inserts = own.waiting_inserts;
        writer.Write(msg);
        const double now = seconds();
        l.fairness.Heard(config_.shard, now, own.inserts, own.waiting_inserts > 0);
        hand_over(l, now);
      }
      if (held) {  // defer_s
        defer_ms_ += static_cast<uint64_t>(
            std::chrono::duration_cast<milliseconds>(tick - last_publish).count());
      }
      last_publish = tick;
      next_publish = std::chrono::steady_clock::now() + config_.limiter_period;
    }
    const auto wait =
        std::chrono::duration_cast<milliseconds>(next_publish - std::chrono::steady_clock::now());
    if (!reader.Wait(std::max(wait, milliseconds(1)))) continue;
    reader.TakeWithInfo([&](const dds::ReplayLimiterCounts& s, const dds_sample_info_t& info) {
      if (dds::GetString(s.header.sender_id) == node_.sender_id()) return;  // our own
      if (s.shards != static_cast<uint32_t>(shards) || s.shard >= s.shards ||
          static_cast<int>(s.shard) == config_.shard) {
        dds_rejects_.Add(RejectReason::kBadField);
        return;
      }
      if (!AcceptPinned(pins[s.shard], validator, reader, s, info, dds_rejects_)) return;
      for (Limited& l : limited) {
        if (l.table->options().name != dds::GetString(s.table)) continue;
        l.peers[s.shard] = {s.inserts, s.samples, s.waiting_inserts};
        l.heard[s.shard] = true;
        l.fairness.Heard(static_cast<int>(s.shard), seconds(), s.inserts, s.waiting_inserts > 0);
      }
    });
    for (Limited& l : limited) hand_over(l, seconds());
  }
}

}  // namespace apprentice::replay
