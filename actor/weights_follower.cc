#include "actor/weights_follower.h"

#include <spdlog/spdlog.h>

#include "core/common/error.h"
#include "core/dds/sequence.h"

namespace apprentice::actor {

WeightsFollower::WeightsFollower(dds::Node& node, policy::ActingPolicy& policy, dds::RejectCounters* rejects)
    : reader_(node),
      validator_(node.run_id(),
                 [&] {
                   dds::ValidationLimits l;
                   l.obs_dim = static_cast<uint32_t>(policy.obs_dim());
                   l.policy_layout_hash = policy.parameters().layout().Hash();
                   return l;
                 }(),
                 rejects),
      policy_(policy),
      rejects_(rejects) {}

bool WeightsFollower::Poll() {
  reader_.TakeValid(validator_, [&](const dds::PolicyWeights& w) {
    // Newer: a higher version of the same learner, or any version of a learner that restarted
    // since (a newer incarnation resumes from its checkpoint, whose version may be lower than
    // what the dead learner published last; its weights must still be adopted).
    const uint64_t incarnation = w.header.incarnation;
    const bool newer_learner = incarnation > std::max(incarnation_, pending_incarnation_);
    const bool same_learner = incarnation == std::max(incarnation_, pending_incarnation_);
    if (!newer_learner && !(same_learner && w.version > std::max(version_, pending_version_))) return;
    if (newer_learner && incarnation_ != 0) {
      spdlog::info("the learner restarted: following its weights from v{}", w.version);
      newest_seen_ = 0;
    }
    newest_seen_ = std::max(newest_seen_, w.version);
    pending_ = true;
    pending_incarnation_ = incarnation;
    pending_version_ = w.version;
    pending_layout_ = w.layout;
    pending_hash_ = w.layout_hash;
    const auto values = dds::View(w.parameters), mean = dds::View(w.obs_mean), var = dds::View(w.obs_var);
    pending_values_.assign(values.begin(), values.end());
    pending_stats_.mean.assign(mean.begin(), mean.end());
    pending_stats_.var.assign(var.begin(), var.end());
    pending_stats_.count = w.obs_count;
  });
  const auto last = validator_.last_rejection();
  if (validator_.rejected() > rejected_logged_) {
    rejected_logged_ = validator_.rejected();
    if (last) spdlog::warn("rejected policy weights: {} ({})", dds::RejectReasonName(last->reason), last->detail);
  }
  return pending_;
}

bool WeightsFollower::Apply() {
  if (!pending_) return false;
  pending_ = false;
  try {
    policy_.Load(pending_layout_, pending_hash_, pending_values_,
                 pending_stats_.mean.empty() ? nullptr : &pending_stats_);
    version_ = pending_version_;
    incarnation_ = pending_incarnation_;
    ++loads_;
    return true;
  } catch (const Error& e) {
    ++rejected_;
    if (rejects_ != nullptr) rejects_->Add(dds::RejectReason::kLayoutMismatch);
    spdlog::warn("ignoring policy weights v{}: {}", pending_version_, e.what());
    pending_version_ = version_;
    pending_incarnation_ = incarnation_;
    return false;
  }
}

}  // namespace apprentice::actor
