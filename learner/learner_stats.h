// The learner's statistics topic (LearnerStats, about once a second, best effort) and the
// replay server's progress as the learner sees it (env steps = the server's total inserts).
// Not thread-safe.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "core/dds/node.h"
#include "core/dds/reader.h"
#include "core/dds/validation.h"
#include "core/dds/writer.h"

namespace apprentice::learner {

struct LearnerStatsFields {
  uint64_t updates = 0;
  double updates_per_s = 0;
  uint64_t env_steps = 0;
  uint64_t policy_version = 0;
  uint64_t discriminator_version = 0;
  double critic_loss = 0;
  double actor_loss = 0;
  double mean_q = 0;
  double mean_abs_td_error = 0;
  double priority_mean = 0;
  double sample_wait_fraction = 0;
  std::vector<std::pair<std::string, double>> extra;  // named figures (names ≤ 47 chars)
};

class LearnerStatsPublisher {
 public:
  LearnerStatsPublisher(dds::Node& node, std::string algorithm);
  void Publish(const LearnerStatsFields& fields);

 private:
  dds::Writer<dds::LearnerStats> writer_;
  std::string algorithm_;
  std::vector<dds::NamedValue> extra_;
};

// Follows ReplayStats: the newest total_inserts (agent steps stored, demos excluded) and size,
// summed over the replay servers heard from (one per shard, by sender id).
class ReplayProgress {
 public:
  explicit ReplayProgress(dds::Node& node);
  void Poll();  // never blocks
  uint64_t env_steps() const { return env_steps_; }
  uint64_t replay_size() const { return size_; }
  bool seen() const { return seen_; }

 private:
  dds::Reader<dds::ReplayStats> reader_;
  dds::Validator<dds::ReplayStats> validator_;
  uint64_t env_steps_ = 0, size_ = 0;
  bool seen_ = false;
  std::map<std::string, std::pair<uint64_t, uint64_t>> by_sender_;  // inserts, size
};

// Running mean of values added since the last Take(), for stats windows.
class WindowMean {
 public:
  void Add(double v) {
    sum_ += v;
    ++n_;
  }
  // The mean since the last Take (the previous mean when nothing was added).
  double Take() {
    if (n_ > 0) last_ = sum_ / static_cast<double>(n_);
    sum_ = 0;
    n_ = 0;
    return last_;
  }

 private:
  double sum_ = 0, last_ = 0;
  uint64_t n_ = 0;
};

}  // namespace apprentice::learner
