#include "tools/stats_collector.h"

#include <algorithm>
#include <numeric>

#include "core/dds/sequence.h"

namespace apprentice::tools {
namespace {

double Mean(const std::deque<double>& v) {
  return v.empty() ? 0.0 : std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

void PushBounded(std::deque<double>& v, double x, size_t n) {
  v.push_back(x);
  while (v.size() > n) v.pop_front();
}

}  // namespace

std::vector<std::string> RowColumns() {
  return {"wall_s",
          "env_steps",
          "env_steps_per_s",
          "actors",
          "actor_policy_version",
          "learner_updates",
          "updates_per_s",
          "policy_version",
          "critic_loss",
          "actor_loss",
          "mean_q",
          "replay_size",
          "demo_count",
          "replay_samples_per_s",
          "train_return",
          "train_sparse_return",
          "eval_return",
          "eval_success",
          "eval_episodes",
          "discriminator_version",
          "disc_expert_accuracy",
          "disc_policy_accuracy",
          "rejected",
          "replay_inserts",
          "replay_rejects",
          "actor_steps_acked",
          "replay_rejected_steps",
          "replay_lost",
          "learner_rejects",
          "actor_rejects",
          "evaluator_rejects",
          "learner_env_steps"};
}

std::vector<double> RowValues(const MonitorRow& r) {
  return {r.wall_s,
          static_cast<double>(r.env_steps),
          r.env_steps_per_s,
          static_cast<double>(r.actors),
          static_cast<double>(r.actor_policy_version),
          static_cast<double>(r.learner_updates),
          r.updates_per_s,
          static_cast<double>(r.policy_version),
          r.critic_loss,
          r.actor_loss,
          r.mean_q,
          static_cast<double>(r.replay_size),
          static_cast<double>(r.demo_count),
          r.replay_samples_per_s,
          r.train_return,
          r.train_sparse_return,
          r.eval_return,
          r.eval_success,
          static_cast<double>(r.eval_episodes),
          static_cast<double>(r.discriminator_version),
          r.disc_expert_accuracy,
          r.disc_policy_accuracy,
          static_cast<double>(r.rejected),
          static_cast<double>(r.replay_inserts),
          static_cast<double>(r.replay_rejects),
          static_cast<double>(r.actor_steps_acked),
          static_cast<double>(r.replay_rejected_steps),
          static_cast<double>(r.replay_lost),
          static_cast<double>(r.learner_rejects),
          static_cast<double>(r.actor_rejects),
          static_cast<double>(r.evaluator_rejects),
          static_cast<double>(r.learner_env_steps)};
}

int64_t UnaccountedSteps(const MonitorRow& r) {
  return static_cast<int64_t>(r.actor_steps_acked) -
         static_cast<int64_t>(r.replay_inserts + r.replay_rejected_steps + r.replay_lost);
}

bool UnaccountedBeyondTransit(const MonitorRow& r) {
  if (r.replay_inserts == 0) return false;
  const double gap = static_cast<double>(UnaccountedSteps(r));
  return gap > 20000.0 && gap > 3.0 * r.env_steps_per_s;
}

void RestartSafeCounts::Update(const std::string& sender, uint64_t incarnation, uint64_t count,
                               bool total) {
  auto [it, fresh] = senders_.try_emplace(sender);
  Sender& s = it->second;
  if (!fresh && incarnation < s.incarnation) return;  // a late sample of a finished incarnation
  if (!fresh && incarnation > s.incarnation) {
    s.finished += s.count;  // the restarted sender counts from 0 again
    s.count = 0;
  }
  if (total) s.finished = 0;  // ... unless it went on from its earlier count
  s.incarnation = incarnation;
  s.count = std::max(s.count, count);
}

uint64_t RestartSafeCounts::Total(const std::string& sender) const {
  const auto it = senders_.find(sender);
  return it == senders_.end() ? 0 : it->second.finished + it->second.count;
}

StatsCollector::StatsCollector(dds::Node& node, size_t window)
    : learner_(node),
      actors_(node),
      replay_(node),
      discriminator_(node),
      episodes_(node),
      v_learner_(node.run_id(), {}, &rejects_),
      v_actors_(node.run_id(), {}, &rejects_),
      v_replay_(node.run_id(), {}, &rejects_),
      v_disc_(node.run_id(), {}, &rejects_),
      v_episodes_(node.run_id(), {}, &rejects_),
      window_(window) {}

template <typename Sample>
void StatsCollector::Record(const char* topic, const Sample& sample) {
  if (recorder_ == nullptr) return;
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - record_start_).count();
  recorder_->Record(wall, TrainingEnvSteps(), topic, sample.header, FieldsOf(sample));
}

uint64_t StatsCollector::TrainingEnvSteps() const {
  uint64_t steps = 0;
  for (const auto& [id, a] : actor_state_)
    if (!a.evaluation) steps += a.env_steps;
  return steps;
}

void StatsCollector::Poll() {
  learner_.TakeValid(v_learner_, [&](const dds::LearnerStats& s) {
    Record("learner", s);
    seen_learner_ = true;
    latest_.learner_updates = s.updates;
    latest_.learner_env_steps = s.env_steps;
    latest_.updates_per_s = s.updates_per_s;
    latest_.policy_version = s.policy_version;
    latest_.critic_loss = s.critic_loss;
    latest_.actor_loss = s.actor_loss;
    latest_.mean_q = s.mean_q;
    for (const auto& v : dds::View(s.extra))
      if (dds::GetString(v.name) == "rejects")
        latest_.learner_rejects = static_cast<uint64_t>(v.value);
  });
  actors_.TakeValid(v_actors_, [&](const dds::ActorStats& s) {
    const std::string id(dds::GetString(s.header.sender_id));
    bool totals = false;
    double acked = -1, rejects = 0;
    for (const auto& v : dds::View(s.extra)) {
      const std::string_view name = dds::GetString(v.name);
      if (name == "rejects") rejects = v.value;
      if (name == "counts_resumed") totals = v.value > 0;
      if (name == "steps_published") acked = v.value;
    }
    actor_steps_.Update(id, s.header.incarnation, s.env_steps, totals);
    if (acked >= 0)
      actor_acked_.Update(id, s.header.incarnation, static_cast<uint64_t>(acked), totals);
    actor_state_[id] = {actor_steps_.Total(id), actor_acked_.Total(id),
                        s.env_steps_per_s,      s.evaluation,
                        s.policy_version,       static_cast<uint64_t>(rejects)};
    Record("actor", s);
  });
  replay_.TakeValid(v_replay_, [&](const dds::ReplayStats& s) {
    Record("replay", s);
    uint64_t rejects = 0;
    for (const auto& r : dds::View(s.rejects)) rejects += static_cast<uint64_t>(r.value);
    uint64_t rejected_steps = 0, lost = 0;
    for (const auto& v : dds::View(s.extra)) {
      const std::string_view name = dds::GetString(v.name);
      if (name.ends_with(".rejected_steps")) rejected_steps += static_cast<uint64_t>(v.value);
      if (name.ends_with(".lost_to_restarts")) lost += static_cast<uint64_t>(v.value);
    }
    replay_state_[std::string(dds::GetString(s.header.sender_id))] = {
        s.size, s.demo_count, s.total_inserts, rejects, rejected_steps, lost, s.samples_per_s};
    ReplayState sum{};
    for (const auto& [id, r] : replay_state_) {
      sum.size += r.size;
      sum.demo_count += r.demo_count;
      sum.inserts += r.inserts;
      sum.rejects += r.rejects;
      sum.rejected_steps += r.rejected_steps;
      sum.lost += r.lost;
      sum.samples_per_s += r.samples_per_s;
    }
    latest_.replay_size = sum.size;
    latest_.demo_count = sum.demo_count;
    latest_.replay_samples_per_s = sum.samples_per_s;
    latest_.replay_inserts = sum.inserts;
    latest_.replay_rejects = sum.rejects;
    latest_.replay_rejected_steps = sum.rejected_steps;
    latest_.replay_lost = sum.lost;
  });
  discriminator_.TakeValid(v_disc_, [&](const dds::DiscriminatorStats& s) {
    Record("discriminator", s);
    latest_.discriminator_version = s.version;
    latest_.disc_expert_accuracy = s.expert_accuracy;
    latest_.disc_policy_accuracy = s.policy_accuracy;
  });
  episodes_.TakeValid(v_episodes_, [&](const dds::EpisodeResult& e) {
    Record("episode", e);
    if (e.evaluation) {
      PushBounded(eval_returns_, e.dense_return, window_);
      PushBounded(eval_success_, e.success ? 1.0 : 0.0, window_);
      ++latest_.eval_episodes;
    } else {
      PushBounded(train_returns_, e.dense_return, window_);
      PushBounded(train_sparse_, e.sparse_return, window_);
    }
  });
}

MonitorRow StatsCollector::Row(double wall_s) {
  MonitorRow row = latest_;
  row.wall_s = wall_s;
  row.actor_steps_acked = 0;
  row.env_steps_per_s = 0;
  row.actors = 0;
  row.actor_rejects = row.evaluator_rejects = 0;
  bool first = true;
  row.env_steps = TrainingEnvSteps();
  for (const auto& [id, a] : actor_state_) {
    (a.evaluation ? row.evaluator_rejects : row.actor_rejects) += a.rejects;
    if (a.evaluation) continue;
    row.actor_policy_version =
        first ? a.policy_version : std::min(row.actor_policy_version, a.policy_version);
    first = false;
    row.actor_steps_acked += a.steps_acked;
    row.env_steps_per_s += a.rate;
    ++row.actors;
  }
  // An actor seen for the first time brings its whole count (a resumed actor's, or any actor's
  // for a monitor started late): the window starts again rather than show it as a rate.
  if (row.actors != rate_actors_) {
    env_steps_rate_ = WindowRate();
    rate_actors_ = row.actors;
  }
  const double windowed = env_steps_rate_.Add(wall_s, row.env_steps);
  if (windowed >= 0) row.env_steps_per_s = windowed;
  row.train_return = Mean(train_returns_);
  row.train_sparse_return = Mean(train_sparse_);
  row.eval_return = Mean(eval_returns_);
  row.eval_success = Mean(eval_success_);
  row.rejected = rejects_.Total();
  return row;
}

}  // namespace apprentice::tools
