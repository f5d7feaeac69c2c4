// Follows the policy weights topic in two phases, so a caller can finish work done with the old
// weights first: Poll() (never blocks) stages the newest valid weights whose version is newer
// than the one acting, or whose learner restarted since (a newer incarnation: a resumed learner
// may publish a lower version than its predecessor's last); Apply() loads them. Weights of another
// layout, or malformed ones, are counted and ignored (the old weights keep acting).
//
// Trust without DDS Security (README, Security): only weights whose sender id is the run's
// learner (dds.learner_id) and, of the writers claiming it, the one first heard from (a new
// writer only as a restarted learner: newer start, the old writer gone; core/dds/writer_pin.h)
// are taken; a version more than max_version_jump ahead of the one acting is rejected, so one
// forged sample cannot put a version in place that the learner's own never overtake.
//
// Apply() also measures how long after the learner published them the weights start acting
// (its wall clock in the sample header against this host's: meaningful where the clocks agree,
// e.g. one machine or NTP) and logs it at debug level, so benchmarks can take percentiles over
// every publication (scripts/bench/cluster.sh).
#pragma once

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "core/dds/node.h"
#include "core/dds/reader.h"
#include "core/dds/validation.h"
#include "core/dds/writer_pin.h"
#include "core/policy/acting_policy.h"

namespace apprentice::actor {

struct WeightsTrust {
  std::string learner_id;               // "": any sender id
  uint64_t max_version_jump = 1000000;  // 0: no bound
};

class WeightsFollower {
 public:
  WeightsFollower(dds::Node& node, policy::ActingPolicy& policy, dds::RejectCounters* rejects,
                  WeightsTrust trust = {});
  // True when newer weights are staged (by this or an earlier call).
  bool Poll();
  // Loads the staged weights; true if it did (false when none, or they do not fit).
  bool Apply();
  uint64_t version() const { return version_; }  // 0: none loaded yet
  // The learner's env steps and updates when it published the acting weights.
  uint64_t env_steps() const { return env_steps_; }
  uint64_t learner_updates() const { return learner_updates_; }
  uint64_t newest_seen() const { return newest_seen_; }
  uint64_t loads() const { return loads_; }
  uint64_t rejected() const { return rejected_; }
  // Publication to Apply() of the acting weights, in ms (wall clocks; 0 before any).
  double last_latency_ms() const { return last_latency_ms_; }

 private:
  dds::Reader<dds::PolicyWeights> reader_;
  dds::Validator<dds::PolicyWeights> validator_;
  dds::WriterPin pin_;
  WeightsTrust trust_;
  policy::ActingPolicy& policy_;
  dds::RejectCounters* rejects_;
  std::string pending_layout_;
  uint64_t pending_hash_ = 0, pending_version_ = 0;
  std::vector<float> pending_values_;
  nets::NormaliserState pending_stats_;
  bool pending_ = false;
  uint64_t incarnation_ = 0, pending_incarnation_ = 0;  // the learner node's start time
  uint64_t version_ = 0, newest_seen_ = 0, loads_ = 0, rejected_ = 0, rejected_logged_ = 0;
  uint64_t env_steps_ = 0, learner_updates_ = 0, pending_env_steps_ = 0, pending_updates_ = 0;
  int64_t pending_stamp_ns_ = 0;
  double last_latency_ms_ = 0;
  std::chrono::steady_clock::time_point next_log_{};
};

}  // namespace apprentice::actor
