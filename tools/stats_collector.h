// Gathers the stats topics of one run (learner, actors, replay server, discriminator, episode
// results) into one row per reading, for the monitor's live view, CSV/JSONL logs and the
// launcher's progress line.
#pragma once

#include <chrono>
#include <cstdint>
#include <deque>
#include <map>
#include <string>
#include <vector>

#include "core/dds/node.h"
#include "core/dds/reader.h"
#include "core/dds/validation.h"
#include "tools/stats_recorder.h"
#include "tools/window_rate.h"

namespace apprentice::tools {

struct MonitorRow {
  double wall_s = 0;
  uint64_t env_steps = 0;  // sum over training actors, restarts included (never decreases)
  // The rate of env_steps over the last 10 s of rows, since the number of training actors last
  // changed (before that spans 1 s: the actors' own rates, summed).
  double env_steps_per_s = 0;
  int actors = 0;
  uint64_t actor_policy_version = 0;  // oldest policy version any training actor acts with
  uint64_t learner_updates = 0;
  uint64_t learner_env_steps = 0;  // LearnerStats.env_steps: the steps the learner's data holds
  double updates_per_s = 0;
  uint64_t policy_version = 0;
  double critic_loss = 0, actor_loss = 0, mean_q = 0;
  uint64_t replay_size = 0, demo_count = 0;
  double replay_samples_per_s = 0;
  double train_return = 0;  // mean dense return of the last training episodes
  double train_sparse_return = 0;
  double eval_return = 0;  // mean dense return of the last evaluation episodes
  double eval_success = 0;
  uint64_t eval_episodes = 0;
  uint64_t discriminator_version = 0;
  double disc_expert_accuracy = 0, disc_policy_accuracy = 0;
  uint64_t rejected = 0;        // stats samples this monitor rejected
  uint64_t replay_inserts = 0;  // ReplayStats.total_inserts: agent steps the replay took
  uint64_t replay_rejects = 0;  // sum of the replay server's reject counters
  // Step accounting (README "Faults and loss bounds"): what the actors had acknowledged by a
  // replay server (restarts included) against what it inserted, rejected, or lost to restarts.
  uint64_t actor_steps_acked = 0;
  uint64_t replay_rejected_steps = 0;
  uint64_t replay_lost = 0;
  // Samples each process rejected (malformed, forged, from an unexpected sender; their
  // "rejects" stats value): the learner's, the training actors' sum, the evaluator's.
  uint64_t learner_rejects = 0;
  uint64_t actor_rejects = 0;
  uint64_t evaluator_rejects = 0;
};

// A counter each sender publishes from its own start (e.g. an actor's env_steps): the sum over
// senders, kept from going backwards when a sender restarts. Per sender id, the last count of
// every finished incarnation (header.incarnation: the node's start time) is kept and the newest
// incarnation's count added to it. Samples of an older incarnation than the newest seen are
// ignored. A sender that itself goes on counting from its earlier incarnation (an actor with
// --counters --resume: `total` true) reports totals, which replace rather than add.
class RestartSafeCounts {
 public:
  void Update(const std::string& sender, uint64_t incarnation, uint64_t count, bool total = false);
  // finished incarnations + the current count, of one sender (0 when never seen).
  uint64_t Total(const std::string& sender) const;

 private:
  struct Sender {
    uint64_t incarnation = 0;
    uint64_t count = 0;     // of the current incarnation
    uint64_t finished = 0;  // sum of the last counts of earlier incarnations
  };
  std::map<std::string, Sender> senders_;
};

// Acknowledged actor steps that the replay server neither inserted, rejected nor counted as lost:
// what is in transit (the processes report a second apart), or steps vanishing uncounted.
int64_t UnaccountedSteps(const MonitorRow& row);
// The gap is beyond transit: over 20k steps and over 3 s of actor output, in a run whose actors
// feed a replay server (the on-policy learners take chunks themselves: no inserts, no check).
bool UnaccountedBeyondTransit(const MonitorRow& row);

// Column names and values, in the same order; the CSV header and the JSONL keys.
std::vector<std::string> RowColumns();
std::vector<double> RowValues(const MonitorRow& row);

// Not thread-safe: one thread calls Poll() and Row().
class StatsCollector {
 public:
  // window: how many recent episodes the train/eval returns average over.
  explicit StatsCollector(dds::Node& node, size_t window = 10);
  // Takes whatever arrived; never blocks.
  void Poll();
  // One row at wall_s (seconds, non-decreasing from call to call: rates are taken over rows).
  MonitorRow Row(double wall_s);
  bool seen_learner() const { return seen_learner_; }
  // From now on every valid sample Poll() takes is also written to recorder (all fields, extras
  // included), stamped with seconds since start. nullptr stops recording.
  void RecordTo(StatsRecorder* recorder, std::chrono::steady_clock::time_point start) {
    recorder_ = recorder;
    record_start_ = start;
  }

 private:
  dds::RejectCounters rejects_;
  dds::Reader<dds::LearnerStats> learner_;
  dds::Reader<dds::ActorStats> actors_;
  dds::Reader<dds::ReplayStats> replay_;
  dds::Reader<dds::DiscriminatorStats> discriminator_;
  dds::Reader<dds::EpisodeResult> episodes_;
  dds::Validator<dds::LearnerStats> v_learner_;
  dds::Validator<dds::ActorStats> v_actors_;
  dds::Validator<dds::ReplayStats> v_replay_;
  dds::Validator<dds::DiscriminatorStats> v_disc_;
  dds::Validator<dds::EpisodeResult> v_episodes_;
  template <typename Sample>
  void Record(const char* topic, const Sample& sample);
  uint64_t TrainingEnvSteps() const;

  size_t window_;
  StatsRecorder* recorder_ = nullptr;
  std::chrono::steady_clock::time_point record_start_;
  MonitorRow latest_;
  bool seen_learner_ = false;
  struct ActorState {
    uint64_t env_steps;
    uint64_t steps_acked;
    double rate;
    bool evaluation;
    uint64_t policy_version;
    uint64_t rejects;
  };
  std::map<std::string, ActorState> actor_state_;
  WindowRate env_steps_rate_;
  int rate_actors_ = 0;  // training actors when the window started
  // The newest figures of each replay server (one per shard, by sender id): rows show their sum.
  struct ReplayState {
    uint64_t size, demo_count, inserts, rejects, rejected_steps, lost;
    double samples_per_s;
  };
  std::map<std::string, ReplayState> replay_state_;
  RestartSafeCounts actor_steps_, actor_acked_;
  std::deque<double> train_returns_, train_sparse_, eval_returns_, eval_success_;
};

}  // namespace apprentice::tools
