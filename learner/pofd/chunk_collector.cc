#include "learner/pofd/chunk_collector.h"

#include <spdlog/spdlog.h>

#include "core/dds/reader.h"
#include "core/dds/sequence.h"

namespace apprentice::learner::pofd {

replay::ChunkView OwnedChunk::View() const {
  replay::ChunkView v;
  v.sender_id = stream;
  v.env_index = env_index;
  v.episode_id = episode_id;
  v.policy_version = policy_version;
  v.obs_dim = obs_dim;
  v.act_dim = act_dim;
  v.num_steps = static_cast<uint32_t>(steps);
  v.evaluation = evaluation;
  v.observations = obs;
  v.actions = act;
  v.rewards = rew;
  v.dense_rewards = dense;
  v.behaviour_log_probs = logp;
  v.step_flags = flags;
  v.boundary_steps = boundaries;
  v.boundary_next_observations = boundary_next;
  return v;
}

ChunkCollector::ChunkCollector(dds::Node& node, int obs_dim, int act_dim, size_t capacity_steps,
                               dds::RejectCounters* rejects)
    : node_(node),
      obs_dim_(obs_dim),
      act_dim_(act_dim),
      capacity_steps_(capacity_steps),
      rejects_(rejects) {
  thread_ = std::thread([this] { Loop(); });
}

ChunkCollector::~ChunkCollector() { Close(); }

void ChunkCollector::Close() {
  closed_ = true;
  if (thread_.joinable()) thread_.join();
  cv_.notify_all();
}

void ChunkCollector::Loop() {
  try {
    dds::Reader<dds::TrajectoryChunk> reader(node_);
    dds::ValidationLimits limits;
    limits.obs_dim = static_cast<uint32_t>(obs_dim_);
    limits.act_dim = static_cast<uint32_t>(act_dim_);
    dds::Validator<dds::TrajectoryChunk> validator(node_.run_id(), limits, rejects_);
    while (!closed_) {
      if (!reader.Wait(std::chrono::milliseconds(50))) continue;
      std::vector<OwnedChunk> got;
      reader.Take([&](const dds::TrajectoryChunk& c) {
        if (!validator.Accept(c)) return;
        const auto logp = dds::View(c.behaviour_log_probs);
        if (logp.size() != c.num_steps) return;  // not a Gaussian behaviour policy: unusable
        OwnedChunk o;
        o.stream = std::string(dds::GetString(c.header.sender_id));
        o.env_index = c.env_index;
        o.episode_id = c.episode_id;
        o.policy_version = c.policy_version;
        o.evaluation = c.evaluation;
        o.obs_dim = c.obs_dim;
        o.act_dim = c.act_dim;
        o.steps = static_cast<int>(c.num_steps);
        auto copy = [](auto span, auto& out) { out.assign(span.begin(), span.end()); };
        copy(dds::View(c.observations), o.obs);
        copy(dds::View(c.actions), o.act);
        copy(dds::View(c.rewards), o.rew);
        copy(dds::View(c.dense_rewards), o.dense);
        copy(logp, o.logp);
        copy(dds::View(c.step_flags), o.flags);
        copy(dds::View(c.boundary_steps), o.boundaries);
        copy(dds::View(c.boundary_next_observations), o.boundary_next);
        got.push_back(std::move(o));
      });
      std::lock_guard<std::mutex> lock(mu_);
      counters_.rejected = validator.rejected();
      for (auto& o : got) {
        ++counters_.received;
        if (o.evaluation) {
          ++counters_.ignored_chunks;
          continue;
        }
        queued_steps_ += static_cast<size_t>(o.steps);
        queue_.push_back(std::move(o));
        while (queued_steps_ > capacity_steps_ && queue_.size() > 1) {
          queued_steps_ -= static_cast<size_t>(queue_.front().steps);
          queue_.pop_front();
          ++counters_.overflow_chunks;
        }
      }
      if (!got.empty()) cv_.notify_all();
    }
  } catch (const std::exception& e) {
    spdlog::error("chunk collector stopped: {}", e.what());
    closed_ = true;
    cv_.notify_all();
  }
}

bool ChunkCollector::Stale(const OwnedChunk& c, uint64_t min_version) {
  if (c.policy_version >= min_version) return false;
  ++counters_.stale_chunks;
  counters_.stale_steps += static_cast<uint64_t>(c.steps);
  return true;
}

void ChunkCollector::DropOlderThan(uint64_t min_version) {
  std::lock_guard<std::mutex> lock(mu_);
  std::deque<OwnedChunk> kept;
  for (auto& c : queue_) {
    if (Stale(c, min_version)) {
      queued_steps_ -= static_cast<size_t>(c.steps);
    } else {
      kept.push_back(std::move(c));
    }
  }
  queue_.swap(kept);
}

bool ChunkCollector::Fill(RolloutBatch& batch, size_t steps, uint64_t min_version,
                          std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  std::unique_lock<std::mutex> lock(mu_);
  while (batch.size() < steps) {
    while (!queue_.empty() && batch.size() < steps) {
      OwnedChunk c = std::move(queue_.front());
      queue_.pop_front();
      queued_steps_ -= static_cast<size_t>(c.steps);
      if (Stale(c, min_version)) continue;
      batch.Append(c.View());
      counters_.accepted_steps += static_cast<uint64_t>(c.steps);
    }
    if (batch.size() >= steps) break;
    if (closed_ || cv_.wait_until(lock, deadline) == std::cv_status::timeout) break;
  }
  return batch.size() >= steps;
}

CollectorCounters ChunkCollector::counters() const {
  std::lock_guard<std::mutex> lock(mu_);
  return counters_;
}

}  // namespace apprentice::learner::pofd
