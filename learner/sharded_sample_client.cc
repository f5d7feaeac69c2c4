#include "learner/sharded_sample_client.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <thread>

#include "core/common/error.h"
#include "core/dds/sequence.h"
#include "core/replay/shards.h"

namespace apprentice::learner {
namespace {
using Clock = std::chrono::steady_clock;
constexpr int kDemoStream = 1;  // shard 0's second stream: its demonstrations

void Clear(replay::SampleBatch* b) {
  b->batch_size = 0;
  b->keys.clear();
  b->probabilities.clear();
  b->importance_weights.clear();
  b->is_demo.clear();
  b->lengths.clear();
  b->policy_versions.clear();
  b->observations.clear();
  b->actions.clear();
  b->rewards.clear();
  b->dense_rewards.clear();
  b->behaviour_log_probs.clear();
  b->step_flags.clear();
}
}  // namespace

uint64_t ShardedSampleClient::Pool::rows() const {
  uint64_t n = 0;
  for (const auto& b : batches) n += b.batch_size;
  return n - offset;
}

ShardedSampleClient::ShardedSampleClient(dds::Node& node, const SampleClientOptions& client_options,
                                         ShardedSampleOptions options, SampleSpec spec)
    : options_(std::move(options)), spec_(std::move(spec)), rng_(options_.seed) {
  const int n = options_.shards;
  if (n < 1 || n > replay::kMaxReplayShards)
    throw Error(ErrorCode::kInvalidArgument, "sharded sample client: bad shard count");
  const std::string replay_id = options_.replay_id.empty() ? "replay" : options_.replay_id;
  for (int k = 0; k < n; ++k) {
    SampleClientOptions co = client_options;
    co.replay_id =
        client_options.replay_id.empty() ? std::string() : replay::ShardSenderId(replay_id, k, n);
    dds::QosOptions qos;
    if (n > 1) co.partitions = qos.partitions = {replay::ShardPartition(options_.run, k, n)};
    SampleSpec s = spec_;
    clients_.push_back(std::make_unique<SampleClient>(node, co, s));
    priority_writers_.push_back(std::make_unique<dds::Writer<dds::PriorityUpdate>>(
        node, dds::TopicTraits<dds::PriorityUpdate>::kName,
        dds::TopicTraits<dds::PriorityUpdate>::kKind, qos));
    shard_ids_.push_back(replay::ShardSenderId(replay_id, k, n));
  }
  reported_.resize(n);
  pools_.resize(n);
  figures_.resize(n);
  if (n > 1) {
    stats_reader_ = std::make_unique<dds::Reader<dds::ReplayStats>>(node);
    stats_validator_ = std::make_unique<dds::Validator<dds::ReplayStats>>(
        node.run_id(), dds::ValidationLimits{}, nullptr);
    ApplySpec();
  }
}

ShardedSampleClient::~ShardedSampleClient() { Close(); }

void ShardedSampleClient::Close() {
  for (auto& c : clients_) c->Close();
}

// N > 1: the shards' streams draw from all rows (sub-batches of ⌈(B − d) / N⌉), the
// demonstrations stream from shard 0's demonstrations (batches of d = ⌈f·B⌉, or B when
// pretraining); a stream the spec does not use is paused.
void ShardedSampleClient::ApplySpec() {
  const int n = options_.shards;
  const bool demo_only = spec_.min_demo_fraction >= 1.0f;
  const uint32_t b = spec_.batch_size;
  const uint32_t d = std::min(
      b, static_cast<uint32_t>(std::ceil(static_cast<double>(spec_.min_demo_fraction) * b)));
  SampleSpec all = spec_;
  all.min_demo_fraction = 0.0f;
  all.batch_size =
      std::max<uint32_t>(1, (b - d + static_cast<uint32_t>(n) - 1) / static_cast<uint32_t>(n));
  SampleSpec demo = spec_;
  demo.min_demo_fraction = 1.0f;
  demo.batch_size = std::max<uint32_t>(1, d);
  for (int k = 0; k < n; ++k) {
    clients_[k]->Reconfigure(all);
    clients_[k]->Pause(demo_only);
    pools_[k] = Pool{};
  }
  clients_[0]->Reconfigure(demo, kDemoStream);
  clients_[0]->Pause(d == 0, kDemoStream);
  demo_pool_ = Pool{};
}

void ShardedSampleClient::Reconfigure(const SampleSpec& spec) {
  spec_ = spec;
  if (options_.shards == 1) {
    clients_[0]->Reconfigure(spec_);
    return;
  }
  ApplySpec();
}

void ShardedSampleClient::PollStats() {
  if (!stats_reader_) return;
  const std::string weight_key = spec_.table + ".weight_sum";
  const std::string demo_key = spec_.table + ".demo_weight_sum";
  const std::string size_key = spec_.table + ".size";
  const std::string beta_key = spec_.table + ".beta";
  stats_reader_->TakeValid(*stats_validator_, [&](const dds::ReplayStats& s) {
    const std::string_view id = dds::GetString(s.header.sender_id);
    const auto it = std::find(shard_ids_.begin(), shard_ids_.end(), id);
    if (it == shard_ids_.end()) return;
    Reported& r = reported_[static_cast<size_t>(it - shard_ids_.begin())];
    bool have_weight = false, have_demo = false;
    double size = 0;
    for (const auto& v : dds::View(s.extra)) {
      const std::string_view name = dds::GetString(v.name);
      if (name == weight_key) {
        r.mass = v.value;
        have_weight = true;
      } else if (name == demo_key) {
        r.demo_mass = v.value;
        have_demo = true;
      } else if (name == size_key) {
        size = v.value;
      } else if (name == beta_key) {
        r.beta = v.value;
      }
    }
    // The uniform table weighs every row alike: its masses are its counts.
    if (!have_weight) r.mass = size;
    if (!have_demo) r.demo_mass = static_cast<double>(s.demo_count);
    // min_size_to_sample counts agent steps (the demonstrations aside).
    r.size = static_cast<uint64_t>(std::max(0.0, size - static_cast<double>(s.demo_count)));
    r.seen = true;
  });
}

std::vector<double> ShardedSampleClient::Masses() const {
  std::vector<double> m(reported_.size(), 0.0);
  for (size_t k = 0; k < m.size(); ++k)
    if (reported_[k].seen &&
        reported_[k].size >= std::max<uint64_t>(1, options_.min_size_to_sample))
      m[k] = std::max(0.0, reported_[k].mass);
  return m;
}

double ShardedSampleClient::Beta(const std::vector<double>& masses) const {
  double sum = 0, total = 0;
  for (size_t k = 0; k < masses.size(); ++k) {
    sum += masses[k] * reported_[k].beta;
    total += masses[k];
  }
  return total > 0 ? sum / total : options_.beta0;
}

NextStatus ShardedSampleClient::Fill(SampleClient& client, int stream, Pool& pool, uint32_t rows,
                                     Clock::time_point deadline, std::string* message) {
  while (pool.rows() < rows) {
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
    const NextStatus st =
        client.Next(&reply_, std::max(left, std::chrono::milliseconds(0)), message, stream);
    if (st != NextStatus::kOk) return st;
    pool.batches.push_back(std::move(reply_));
    reply_ = replay::SampleBatch{};
  }
  return NextStatus::kOk;
}

void ShardedSampleClient::Take(Pool& pool, uint32_t rows, double mass, int shard,
                               replay::SampleBatch* out) {
  for (uint32_t i = 0; i < rows; ++i) {
    while (pool.offset >= pool.batches.front().batch_size) {
      pool.batches.pop_front();
      pool.offset = 0;
    }
    replay::AppendRow(pool.batches.front(), pool.offset++, out);
    out->probabilities.back() = static_cast<float>(out->probabilities.back() * mass);
    shard_of_row_.push_back(shard);
  }
}

NextStatus ShardedSampleClient::Next(replay::SampleBatch* out, std::chrono::milliseconds timeout,
                                     std::string* message) {
  const int n = options_.shards;
  const auto start = Clock::now();
  auto spent = [&] { wait_s_ += std::chrono::duration<double>(Clock::now() - start).count(); };
  if (n == 1 || spec_.min_demo_fraction >= 1.0f) {
    const NextStatus st = clients_[0]->Next(out, timeout, message, n == 1 ? 0 : kDemoStream);
    spent();
    if (st == NextStatus::kOk) {
      shard_of_row_.assign(out->batch_size, 0);
      figures_[0].rows += out->batch_size;
      figures_[0].expected_rows += out->batch_size;
    }
    return st;
  }
  const auto deadline = start + timeout;
  PollStats();
  const std::vector<double> masses = Masses();
  double total = 0;
  for (double m : masses) total += m;
  const double demo_mass = masses[0] > 0 ? reported_[0].demo_mass : 0.0;
  if (!(total > 0)) {  // no shard has reported a table ready to sample yet
    std::this_thread::sleep_for(std::min(timeout, std::chrono::milliseconds(50)));
    spent();
    return NextStatus::kTimeout;
  }
  // As one server: ⌈f·B⌉ rows from the demonstrations (when there are any), the rest from all.
  const uint32_t b = spec_.batch_size;
  const uint32_t d =
      demo_mass > 0
          ? static_cast<uint32_t>(std::ceil(static_cast<double>(spec_.min_demo_fraction) * b))
          : 0;
  const std::vector<uint32_t> counts = replay::SplitByMass(masses, b - d, rng_);
  NextStatus st = Fill(*clients_[0], kDemoStream, demo_pool_, d, deadline, message);
  for (int k = 0; k < n && st == NextStatus::kOk; ++k)
    st = Fill(*clients_[k], 0, pools_[k], counts[k], deadline, message);
  if (st != NextStatus::kOk) {  // what was buffered stays for the next call
    spent();
    return st;
  }
  Clear(out);
  shard_of_row_.clear();
  Take(demo_pool_, d, demo_mass, 0, out);
  figures_[0].rows += d;
  figures_[0].expected_rows += d;
  for (int k = 0; k < n; ++k) {
    Take(pools_[k], counts[k], masses[k], k, out);
    figures_[k].rows += counts[k];
    figures_[k].expected_rows += (b - d) * masses[k] / total;
    figures_[k].mass = masses[k];
  }
  replay::UnionMix mix;
  mix.total_mass = total;
  mix.demo_mass = demo_mass;
  mix.demo_share = static_cast<double>(d) / b;
  replay::UnionImportanceWeights(mix, Beta(masses), out);
  spent();
  return NextStatus::kOk;
}

void ShardedSampleClient::SendPriorities(const replay::SampleBatch& batch,
                                         const std::vector<float>& priorities,
                                         uint64_t learner_updates) {
  if (priorities.size() != batch.keys.size() || shard_of_row_.size() != batch.keys.size())
    throw Error(ErrorCode::kInvalidArgument,
                "priority update: not the rows of the batch the client gave last");
  for (int k = 0; k < options_.shards; ++k) {
    keys_.clear();
    priorities_.clear();
    for (size_t i = 0; i < batch.keys.size(); ++i) {
      if (shard_of_row_[i] != k) continue;
      keys_.push_back(batch.keys[i]);
      priorities_.push_back(priorities[i]);
    }
    if (keys_.empty()) continue;
    dds::PriorityUpdate msg{};
    dds::SetString(msg.table, spec_.table);
    msg.learner_updates = learner_updates;
    dds::Borrow(msg.keys, keys_);
    dds::Borrow(msg.priorities, priorities_);
    priority_writers_[k]->Write(msg);
    figures_[k].priority_keys += keys_.size();
  }
}

SampleClientCounters ShardedSampleClient::counters() const {
  SampleClientCounters sum;
  auto add = [&](const SampleClient& c) {
    const SampleClientCounters x = c.counters();
    sum.requests += x.requests;
    sum.ok += x.ok;
    sum.not_ready += x.not_ready;
    sum.lost += x.lost;
    sum.ignored += x.ignored;
    sum.rejected += x.rejected;
    sum.shutting_down += x.shutting_down;
    sum.bad_requests += x.bad_requests;
    sum.replies_seen += x.replies_seen;
    sum.unsolicited += x.unsolicited;
    sum.foreign += x.foreign;
    sum.in_flight += x.in_flight;
    sum.ready += x.ready;
    sum.matched_servers += x.matched_servers;
  };
  for (const auto& c : clients_) add(*c);
  return sum;
}

double ShardedSampleClient::wait_seconds() const { return wait_s_; }

}  // namespace apprentice::learner
