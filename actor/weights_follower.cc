#include "actor/weights_follower.h"

#include <spdlog/spdlog.h>

#include <chrono>
#include <optional>

#include "core/common/error.h"
#include "core/dds/sequence.h"

namespace apprentice::actor {

WeightsFollower::WeightsFollower(dds::Node& node, policy::ActingPolicy& policy,
                                 dds::RejectCounters* rejects, WeightsTrust trust)
    : reader_(node),
      validator_(
          node.run_id(),
          [&] {
            dds::ValidationLimits l;
            l.obs_dim = static_cast<uint32_t>(policy.obs_dim());
            l.policy_layout_hash = policy.parameters().layout().Hash();
            return l;
          }(),
          rejects),
      pin_(trust.learner_id),
      trust_(std::move(trust)),
      policy_(policy),
      rejects_(rejects) {}

bool WeightsFollower::Poll() {
  std::optional<dds::Rejection> trust_rejection;
  reader_.TakeWithInfo([&](const dds::PolicyWeights& w, const dds_sample_info_t& info) {
    // Sender and writer first: a forged header must not advance the learner's sequence numbers.
    std::optional<dds::Rejection> r = pin_.Check(
        w.header, info.publication_handle, [&] { return reader_.WriterMatched(pin_.writer()); });
    const uint64_t acting = std::max(version_, pending_version_);
    if (!r && trust_.max_version_jump > 0 && acting > 0 && w.version > acting &&
        w.version - acting > trust_.max_version_jump)
      r = dds::Rejection{dds::RejectReason::kVersionJump,
                         "v" + std::to_string(w.version) + " is more than " +
                             std::to_string(trust_.max_version_jump) + " ahead of v" +
                             std::to_string(acting)};
    if (r) {
      ++rejected_;
      if (rejects_ != nullptr) rejects_->Add(r->reason);
      trust_rejection = std::move(r);
      return;
    }
    if (!validator_.Accept(w)) return;
    pin_.Adopt(w.header, info.publication_handle);
    // Newer: a higher version of the same learner, or any version of a learner that restarted
    // since (a newer incarnation resumes from its checkpoint, whose version may be lower than
    // what the dead learner published last; its weights must still be adopted).
    const uint64_t incarnation = w.header.incarnation;
    const bool newer_learner = incarnation > std::max(incarnation_, pending_incarnation_);
    const bool same_learner = incarnation == std::max(incarnation_, pending_incarnation_);
    if (!newer_learner && !(same_learner && w.version > std::max(version_, pending_version_)))
      return;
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
    pending_env_steps_ = w.env_steps;
    pending_updates_ = w.learner_updates;
    pending_stamp_ns_ = w.header.stamp_ns;
    const auto values = dds::View(w.parameters), mean = dds::View(w.obs_mean),
               var = dds::View(w.obs_var);
    pending_values_.assign(values.begin(), values.end());
    pending_stats_.mean.assign(mean.begin(), mean.end());
    pending_stats_.var.assign(var.begin(), var.end());
    pending_stats_.count = w.obs_count;
  });
  const auto last = trust_rejection ? trust_rejection : validator_.last_rejection();
  const uint64_t rejected = validator_.rejected() + rejected_;
  const auto now = std::chrono::steady_clock::now();
  if (rejected > rejected_logged_ && now >= next_log_) {  // at most every 10 s
    if (last)
      spdlog::warn("rejected {} policy weights, last: {} ({})", rejected - rejected_logged_,
                   dds::RejectReasonName(last->reason), last->detail);
    rejected_logged_ = rejected;
    next_log_ = now + std::chrono::seconds(10);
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
    env_steps_ = pending_env_steps_;
    learner_updates_ = pending_updates_;
    ++loads_;
    last_latency_ms_ = static_cast<double>(dds::NowNs() - pending_stamp_ns_) * 1e-6;
    spdlog::debug("weights v{} acting {:.3f} ms after publication", version_, last_latency_ms_);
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
