#include "learner/learner_stats.h"

#include <algorithm>
#include <cmath>

#include "core/dds/sequence.h"

namespace apprentice::learner {
namespace {
double Finite(double v) { return std::isfinite(v) ? v : 0.0; }
}  // namespace

LearnerStatsPublisher::LearnerStatsPublisher(dds::Node& node, std::string algorithm)
    : writer_(node), algorithm_(std::move(algorithm)) {}

void LearnerStatsPublisher::Publish(const LearnerStatsFields& f) {
  dds::LearnerStats msg{};
  dds::SetString(msg.algorithm, algorithm_);
  msg.updates = f.updates;
  msg.updates_per_s = Finite(f.updates_per_s);
  msg.env_steps = f.env_steps;
  msg.policy_version = f.policy_version;
  msg.discriminator_version = f.discriminator_version;
  // Non-finite figures would be rejected by every reader: report them as 0 (a diverged loss is
  // also visible in the extra "nonfinite_updates" counter the learners keep).
  msg.critic_loss = Finite(f.critic_loss);
  msg.actor_loss = Finite(f.actor_loss);
  msg.mean_q = Finite(f.mean_q);
  msg.mean_abs_td_error = Finite(f.mean_abs_td_error);
  msg.priority_mean = Finite(f.priority_mean);
  msg.sample_wait_fraction = Finite(f.sample_wait_fraction);
  extra_.resize(f.extra.size());
  for (size_t i = 0; i < f.extra.size(); ++i) {
    dds::SetString(extra_[i].name, f.extra[i].first);
    extra_[i].value = Finite(f.extra[i].second);
  }
  dds::Borrow(msg.extra, extra_);
  writer_.Write(msg);
}

ReplayProgress::ReplayProgress(dds::Node& node)
    : reader_(node), validator_(node.run_id(), {}, nullptr) {}

void ReplayProgress::Poll() {
  reader_.TakeValid(validator_, [&](const dds::ReplayStats& s) {
    auto& [inserts, size] = by_sender_[std::string(dds::GetString(s.header.sender_id))];
    inserts = std::max<uint64_t>(inserts, s.total_inserts);
    size = s.size;
    seen_ = true;
  });
  uint64_t inserts = 0, size = 0;
  for (const auto& [sender, figures] : by_sender_) {
    inserts += figures.first;
    size += figures.second;
  }
  env_steps_ = std::max(env_steps_, inserts);
  size_ = size;
}

}  // namespace apprentice::learner
