#include "actor/actor.h"

#include <spdlog/spdlog.h>

#include <chrono>
#include <filesystem>
#include <iterator>
#include <thread>
#include <utility>

#include "core/common/error.h"
#include "core/common/signals.h"
#include "core/dds/dds_error.h"
#include "core/dds/sequence.h"
#include "core/replay/shards.h"

namespace apprentice::actor {
namespace {

using Clock = std::chrono::steady_clock;

// A short writer history: with the replay server's short reader queue, a rate-limited server
// stops the actor within a few chunks instead of hundreds (the replay ratio then holds).
// Write batching packs the K chunks of one step into full packets (Run() flushes once per step):
// about a third of the sendmsg calls, as ddsperf does (scripts/bench/dds.sh).
// With replay shards, the chunks go to the run's partition (discriminator server, on-policy
// learner) and to the partition of this actor's shard (index mod shards), whose server alone
// reads that one: no other shard sees them or holds the actor back.
dds::QosOptions ChunkQos(const ActorSettings& s, const std::string& run, int index) {
  dds::QosOptions q;
  q.stream_max_samples = s.publish_backlog;
  q.write_batching = true;
  if (s.replay_shards > 1)
    q.partitions = {run, replay::ShardPartition(run, replay::ShardOfActor(index, s.replay_shards),
                                                s.replay_shards)};
  return q;
}

}  // namespace

Actor::Actor(dds::Node& node, const Config& config, ActorIdentity identity)
    : node_(node),
      settings_(ReadActorSettings(config)),
      identity_(identity),
      envs_(settings_.task, settings_.task_config, settings_.num_envs, settings_.threads),
      policy_(policy::ReadPolicyConfig(config, envs_.spec()), settings_.seed),
      weights_(node, policy_, &rejects_,
               {settings_.learner_id, settings_.max_weights_version_jump}),
      control_(node, "actor", &rejects_),
      chunk_writer_(node, dds::TopicTraits<dds::TrajectoryChunk>::kName,
                    dds::TopicTraits<dds::TrajectoryChunk>::kKind,
                    ChunkQos(settings_, node.run_id(), identity.index)),
      episode_writer_(node),
      stats_writer_(node),
      assembler_(settings_.num_envs, envs_.spec().obs_dim, envs_.spec().act_dim,
                 settings_.chunk_length, policy_.kind() == policy::PolicyKind::kGaussian),
      noise_(settings_.noise,
             NoiseScaleForActor(settings_.noise_scale, settings_.noise_spread, identity.index,
                                identity.count),
             settings_.ou_theta, settings_.num_envs, envs_.spec().act_low, envs_.spec().act_high),
      rng_(settings_.seed * 1000003ULL + static_cast<uint64_t>(identity.index)),
      obs_before_(size_t(settings_.num_envs) * envs_.spec().obs_dim),
      actions_(size_t(settings_.num_envs) * envs_.spec().act_dim),
      log_probs_(policy_.kind() == policy::PolicyKind::kGaussian ? settings_.num_envs : 0),
      first_(settings_.num_envs, true),
      episode_dense_(settings_.num_envs, 0.0),
      episode_sparse_(settings_.num_envs, 0.0),
      episode_length_(settings_.num_envs, 0),
      stats_ticker_(
          std::chrono::milliseconds(static_cast<int64_t>(settings_.stats_period_s * 1000))),
      require_reader_(settings_.wait_for_replay_s > 0) {
  spdlog::info("actor {} of {}: task {} (obs {}, act {}), {} envs, chunks of {}, noise σ {:.3f}",
               identity.index, identity.count, settings_.task, envs_.spec().obs_dim,
               envs_.spec().act_dim, settings_.num_envs, settings_.chunk_length, noise_.sigma());
  if (settings_.replay_shards > 1)
    spdlog::info("feeding replay shard {} of {}",
                 replay::ShardOfActor(identity.index, settings_.replay_shards),
                 settings_.replay_shards);
  if (!identity_.counters_path.empty()) {
    const std::filesystem::path parent =
        std::filesystem::path(identity_.counters_path).parent_path();
    std::error_code ec;
    if (!parent.empty()) std::filesystem::create_directories(parent, ec);
    saved_counters_ = std::make_unique<PersistentCounters>(identity_.counters_path, "APRACTOR", 7);
    if (identity_.resume_counters) {
      const PersistentCounters& p = *saved_counters_;
      // What the previous process of this actor had stepped, acknowledged and dropped; its
      // chunks in flight were lost with it (the replay server may still have inserted them).
      counters_.env_steps = p.previous(0);
      counters_.episodes = p.previous(1);
      counters_.chunks_written = p.previous(2);
      counters_.chunks_published = p.previous(3);
      counters_.chunks_dropped = p.previous(4);
      counters_.steps_published = p.previous(5);
      counters_.steps_dropped = p.previous(6);
      counters_resumed_ = true;
      spdlog::info("going on counting from {}: {} env steps, {} acknowledged, {} dropped",
                   identity_.counters_path, counters_.env_steps, counters_.steps_published,
                   counters_.steps_dropped);
    }
    SaveCounters();
  }
}

void Actor::SaveCounters() {
  if (!saved_counters_) return;
  PersistentCounters& p = *saved_counters_;
  p.Set(0, counters_.env_steps);
  p.Set(1, counters_.episodes);
  p.Set(2, counters_.chunks_written);
  p.Set(3, counters_.chunks_published);
  p.Set(4, counters_.chunks_dropped);
  p.Set(5, counters_.steps_published);
  p.Set(6, counters_.steps_dropped);
}

bool Actor::ShouldStop() {
  for (auto c : control_.Poll()) {
    if (c == runtime::Command::kStop) stop_ = true;
    if (c == runtime::Command::kPause) paused_ = true;
    if (c == runtime::Command::kResume) paused_ = false;
  }
  return stop_ || TerminationRequested();
}

void Actor::PublishChunk(int env) {
  ChunkData& data = assembler_.Finish(env, weights_.version());
  dds::TrajectoryChunk msg{};
  FillChunkMessage(data, msg);
  const auto start = Clock::now();
  const auto deadline = start + std::chrono::duration<double>(settings_.publish_timeout_s);
  bool sent = false;
  while (!sent) {
    sent = chunk_writer_.Write(msg) == dds::WriteResult::kOk;
    // A stop command must not wait out the flow-control timeout (the launcher's clean stop).
    if (sent || Clock::now() >= deadline || ShouldStop()) break;
  }
  counters_.publish_wait_s += std::chrono::duration<double>(Clock::now() - start).count();
  if (sent) {
    ++counters_.chunks_written;
    ++counters_.chunks_in_flight;
    counters_.steps_in_flight += static_cast<uint64_t>(data.steps());
  } else {
    counters_.steps_dropped += static_cast<uint64_t>(data.steps());
    Drop(1, stop_ ? "its write blocked on flow control (stopping)"
                  : "its write blocked on flow control for actor.publish_timeout_s");
  }
  assembler_.Restart(env);
}

void Actor::DropInFlight(const char* why) {
  counters_.steps_dropped += counters_.steps_in_flight;
  counters_.steps_in_flight = 0;
  const uint64_t chunks = counters_.chunks_in_flight;
  counters_.chunks_in_flight = 0;
  Drop(chunks, why);
}

void Actor::Drop(uint64_t chunks, const char* why) {
  if (chunks == 0) return;
  counters_.chunks_dropped += chunks;
  // Loud, but at most every 5 s when chunks keep going (no replay server in a benchmark).
  static constexpr auto kQuiet = std::chrono::seconds(5);
  const auto now = Clock::now();
  if (last_drop_log_ != Clock::time_point{} && now - last_drop_log_ < kQuiet) return;
  last_drop_log_ = now;
  spdlog::error("DROPPED {} trajectory chunk(s) ({} env steps at most): {}; {} dropped in all",
                chunks, chunks * static_cast<uint64_t>(settings_.chunk_length), why,
                counters_.chunks_dropped);
}

int Actor::SettleDelivery(std::chrono::milliseconds wait) {
  // Acknowledged by every matched reader (also true with none matched: checked below).
  const auto wait_start = Clock::now();
  const bool acked = counters_.chunks_in_flight > 0 && chunk_writer_.WaitForAcks(wait);
  // A wait that blocked and then succeeded may have ended because the reader went away (its
  // lease expired): Cyclone wakes the waiter before the matched status shows the loss. Give the
  // status a moment before reading it, so such chunks count as dropped, not as delivered.
  if (acked && Clock::now() - wait_start > std::chrono::milliseconds(100))
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  dds_publication_matched_status_t m{};
  dds::CheckDds(dds_get_publication_matched_status(chunk_writer_.handle(), &m),
                "publication status");
  // Readers that went away since the last look: total counts matches, current what is left.
  const int64_t unmatched =
      (int64_t{m.total_count} - matched_total_) - (int64_t{m.current_count} - matched_current_);
  matched_total_ = m.total_count;
  matched_current_ = static_cast<int32_t>(m.current_count);
  if (counters_.chunks_in_flight == 0) return matched_current_;
  if (unmatched > 0) {
    // Cyclone forgets what it held for a reader that is gone; the data will not come back.
    DropInFlight(
        "the replay server's chunk reader went away before acknowledging them (its DDS lease "
        "expired: stopped or dead)");
  } else if (matched_current_ == 0) {
    if (!require_reader_) {
      DropInFlight("no replay server is matched (actor.wait_for_replay_s 0)");
    }
  } else if (acked) {
    counters_.chunks_published += counters_.chunks_in_flight;
    counters_.chunks_in_flight = 0;
    counters_.steps_published += counters_.steps_in_flight;
    counters_.steps_in_flight = 0;
  }
  SaveCounters();
  return matched_current_;
}

void Actor::AwaitDelivery() {
  const auto backlog = static_cast<uint64_t>(settings_.publish_backlog);
  auto room = [&](int readers) {
    return counters_.chunks_in_flight < backlog && (readers > 0 || !require_reader_);
  };
  if (room(SettleDelivery(std::chrono::milliseconds(0)))) return;
  const auto start = Clock::now();
  blocked_since_ = start;
  const auto timeout = std::chrono::duration<double>(settings_.publish_timeout_s);
  auto next_log = start + std::chrono::seconds(5);
  bool gave_up = false;
  for (;;) {
    const int readers = SettleDelivery(std::chrono::milliseconds(20));
    if (room(readers) || ShouldStop()) break;
    if (counters_.chunks_in_flight == 0 || readers == 0)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    if (stats_ticker_.Due()) PublishStats(false);
    const auto now = Clock::now();
    if (!gave_up && now - start >= timeout && counters_.chunks_in_flight > 0) {
      DropInFlight("the replay server did not acknowledge them within actor.publish_timeout_s");
      gave_up = true;
    }
    if (now >= next_log) {
      spdlog::warn("blocked for {:.0f} s: {} chunk(s) unacknowledged, {} replay reader(s) matched",
                   std::chrono::duration<double>(now - start).count(), counters_.chunks_in_flight,
                   readers);
      next_log = now + std::chrono::seconds(10);
    }
  }
  const double blocked = std::chrono::duration<double>(Clock::now() - start).count();
  counters_.blocked_s += blocked;
  blocked_since_.reset();
  if (blocked >= 1.0)
    spdlog::info("resumed stepping after {:.1f} s blocked on the replay server", blocked);
}

void Actor::PublishAllPartial() {
  for (int e = 0; e < envs_.size(); ++e)
    if (!assembler_.Empty(e)) PublishChunk(e);
  chunk_writer_.Flush();
}

void Actor::PublishEpisode(int env, const envs::StepResult& last) {
  dds::EpisodeResult r{};
  r.policy_version = weights_.version();
  r.actor_env_steps = counters_.env_steps;
  r.dense_return = episode_dense_[env];
  r.sparse_return = episode_sparse_[env];
  r.length = static_cast<uint32_t>(episode_length_[env]);
  r.terminated = last.terminated;
  r.success = last.success;
  r.evaluation = false;
  episode_writer_.Write(r);
  stats_dense_sum_ += episode_dense_[env];
  stats_sparse_sum_ += episode_sparse_[env];
  ++stats_episodes_;
  ++counters_.episodes;
}

void Actor::PublishStats(bool final) {
  dds::ActorStats s{};
  s.evaluation = false;
  s.num_envs = static_cast<uint32_t>(envs_.size());
  s.env_steps = counters_.env_steps;
  s.env_steps_per_s = final ? 0.0 : step_rate_.Rate(counters_.env_steps);
  s.episodes = counters_.episodes;
  s.mean_dense_return = stats_episodes_ ? stats_dense_sum_ / stats_episodes_ : 0.0;
  s.mean_sparse_return = stats_episodes_ ? stats_sparse_sum_ / stats_episodes_ : 0.0;
  s.policy_version = weights_.version();
  s.weight_version_lag =
      weights_.newest_seen() - std::min(weights_.newest_seen(), weights_.version());
  s.chunks_published = counters_.chunks_published;
  s.chunks_dropped = counters_.chunks_dropped;
  s.publish_wait_s = counters_.publish_wait_s;
  // Includes a wait in progress (stats go out from inside it).
  const double blocked_s =
      counters_.blocked_s +
      (blocked_since_ ? std::chrono::duration<double>(Clock::now() - *blocked_since_).count() : 0);
  std::vector<std::pair<std::string, double>> values = {
      {"noise_sigma", noise_.sigma()},
      {"rejected_samples", static_cast<double>(rejects_.Total())},
      {"blocked_s", blocked_s},
      {"chunks_in_flight", static_cast<double>(counters_.chunks_in_flight)},
      {"chunks_written", static_cast<double>(counters_.chunks_written)},
      {"steps_published", static_cast<double>(counters_.steps_published)},
      {"steps_dropped", static_cast<double>(counters_.steps_dropped)},
      {"paused", paused_ ? 1.0 : 0.0},
      // The counts above go on from an earlier process of this actor: they are totals.
      {"counts_resumed", counters_resumed_ ? 1.0 : 0.0},
  };
  for (auto& v : dds::RejectValues(rejects_)) values.push_back(std::move(v));
  reject_log_.Maybe(rejects_);
  std::vector<dds::NamedValue> extra(values.size());
  for (size_t i = 0; i < extra.size(); ++i) {
    dds::SetString(extra[i].name, values[i].first);
    extra[i].value = values[i].second;
  }
  dds::Borrow(s.extra, extra);
  stats_writer_.Write(s);
  stats_dense_sum_ = stats_sparse_sum_ = 0;
  stats_episodes_ = 0;
}

void Actor::WaitForChunkReader() {
  if (settings_.wait_for_replay_s <= 0) return;
  const auto start = Clock::now();
  const auto limit = std::chrono::duration<double>(settings_.wait_for_replay_s);
  auto next_log = start + std::chrono::seconds(5);
  while (chunk_writer_.MatchedReaders() < 1) {
    if (ShouldStop()) return;
    const auto now = Clock::now();
    if (now - start >= limit) {
      throw Error(ErrorCode::kTimeout,
                  "no replay server took trajectory chunks within " +
                      std::to_string(static_cast<int>(settings_.wait_for_replay_s)) +
                      " s (actor.wait_for_replay_s); is it running, on this DDS domain and run?");
    }
    if (now >= next_log) {
      spdlog::info("waiting for a replay server ({:.0f} s so far)",
                   std::chrono::duration<double>(now - start).count());
      next_log = now + std::chrono::seconds(10);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

void Actor::Run(uint64_t max_env_steps) {
  WaitForChunkReader();
  const auto& spec = envs_.spec();
  const int k = envs_.size(), n = spec.obs_dim, m = spec.act_dim;
  envs_.Reset(settings_.seed * 1000003ULL + static_cast<uint64_t>(identity_.index));
  const auto started = Clock::now();
  while (!ShouldStop()) {
    if (max_env_steps > 0 && counters_.env_steps >= max_env_steps) break;
    if (paused_) {
      // Paused: no stepping, but chunks in flight are still settled and stats still go out
      // (marked paused), so tools see a paused actor and its final acknowledged count.
      if (counters_.chunks_in_flight > 0) {
        SettleDelivery(std::chrono::milliseconds(20));
      } else {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
      if (stats_ticker_.Due()) PublishStats(false);
      continue;
    }
    AwaitDelivery();
    if (stop_ || TerminationRequested()) break;
    if (settings_.lockstep_steps > 0) {
      // Lockstep: exactly lockstep_steps env steps with each version, then wait for the next
      // (the on-policy learner's batch of that version). Which weights act on which step then
      // no longer depends on timing, so a one-actor on-policy run repeats itself for a seed.
      if (weights_.version() == 0 || lockstep_steps_done_ >= settings_.lockstep_steps) {
        PublishAllPartial();
        chunk_writer_.Flush();
        if (weights_.Poll() && weights_.Apply()) {
          lockstep_steps_done_ = 0;
        } else {
          std::this_thread::sleep_for(std::chrono::milliseconds(1));
          if (stats_ticker_.Due()) PublishStats(false);
        }
        continue;
      }
    } else if (weights_.Poll()) {
      // Chunks carry one behaviour version: close the ones the old weights produced first.
      PublishAllPartial();
      if (weights_.Apply()) spdlog::debug("acting with policy v{}", weights_.version());
    }
    const auto obs = envs_.observations();
    std::copy(obs.begin(), obs.end(), obs_before_.begin());
    if (weights_.version() == 0 && settings_.initial == InitialBehaviour::kRandom) {
      RandomActions(actions_, spec.act_low, spec.act_high, rng_);
      if (!log_probs_.empty()) std::fill(log_probs_.begin(), log_probs_.end(), 0.0f);
    } else {
      policy_.Act(obs_before_, k, /*deterministic=*/false, rng_, actions_, log_probs_);
      if (policy_.kind() == policy::PolicyKind::kDeterministic) noise_.Apply(actions_, rng_);
    }
    envs_.Step(actions_);
    counters_.env_steps += static_cast<uint64_t>(k);
    SaveCounters();
    lockstep_steps_done_ += static_cast<uint64_t>(k);
    const auto results = envs_.results();
    const auto next = envs_.observations();
    const auto finals = envs_.final_observations();
    for (int e = 0; e < k; ++e) {
      const auto& r = results[e];
      const bool ended = r.terminated || r.truncated;
      const auto next_obs =
          ended ? finals.subspan(size_t(e) * n, n) : next.subspan(size_t(e) * n, n);
      assembler_.Record(e, std::span<const float>(obs_before_).subspan(size_t(e) * n, n),
                        std::span<const float>(actions_).subspan(size_t(e) * m, m),
                        log_probs_.empty() ? 0.0f : log_probs_[e], r, first_[e], next_obs);
      episode_dense_[e] += r.dense_reward;
      episode_sparse_[e] += r.reward;
      ++episode_length_[e];
      first_[e] = ended;
      if (ended) {
        PublishEpisode(e, r);
        episode_dense_[e] = episode_sparse_[e] = 0.0;
        episode_length_[e] = 0;
        noise_.ResetEnv(e);
      }
      if (assembler_.Full(e)) PublishChunk(e);
    }
    chunk_writer_.Flush();
    if (stats_ticker_.Due()) PublishStats(false);
  }
  PublishAllPartial();
  SettleDelivery(std::chrono::seconds(2));
  DropInFlight("not acknowledged by the replay server when the actor stopped");
  PublishStats(true);
  const double seconds = std::chrono::duration<double>(Clock::now() - started).count();
  spdlog::info(
      "actor stopping: {} env steps, {} episodes, {} chunks delivered ({} dropped), "
      "blocked_s={:.1f}, steps_per_s={:.1f}",
      counters_.env_steps, counters_.episodes, counters_.chunks_published, counters_.chunks_dropped,
      counters_.blocked_s, seconds > 0 ? counters_.env_steps / seconds : 0.0);
}

}  // namespace apprentice::actor
