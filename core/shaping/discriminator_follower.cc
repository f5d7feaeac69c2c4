#include "core/shaping/discriminator_follower.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <thread>

#include "core/common/error.h"

namespace apprentice::shaping {
namespace {

dds::ValidationLimits Limits(const DiscriminatorModel& model) {
  dds::ValidationLimits l;
  l.discriminator_layout_hash = model.net().parameters().layout().Hash();
  return l;
}

}  // namespace

DiscriminatorFollower::DiscriminatorFollower(dds::Node& node, DiscriminatorModel& model,
                                             FollowerOptions options, dds::RejectCounters* rejects)
    : reader_(node),
      validator_(node.run_id(), Limits(model), rejects),
      model_(model),
      options_(options),
      last_(std::chrono::steady_clock::now()) {}

bool DiscriminatorFollower::PollAndLog() {
  const bool loaded = Poll();
  if (loaded && loads_ == 1) spdlog::info("discriminator weights {}: shaping on", Describe());
  const bool now_stale = stale();
  if (now_stale && !warned_stale_)
    spdlog::warn("{}: training goes on with these weights", Describe());
  if (!now_stale && warned_stale_) spdlog::info("{}: discriminator back", Describe());
  warned_stale_ = now_stale;
  return loaded;
}

bool DiscriminatorFollower::Poll() {
  bool loaded = false;
  reader_.TakeValid(validator_, [&](const dds::DiscriminatorWeights& w) {
    // A restarted server (new incarnation) starts its versions again: take its weights too.
    const bool newer = w.header.incarnation != incarnation_ || w.version > version_ || loads_ == 0;
    if (!newer) return;
    try {
      model_.Load(w);
    } catch (const Error& e) {
      spdlog::warn("discriminator weights v{} not loaded: {}", w.version, e.what());
      return;
    }
    version_ = w.version;
    updates_ = w.updates;
    incarnation_ = w.header.incarnation;
    ++loads_;
    last_ = std::chrono::steady_clock::now();
    loaded = true;
  });
  return loaded;
}

bool DiscriminatorFollower::WaitForFirst(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!has_weights()) {
    const auto now = std::chrono::steady_clock::now();
    if (now >= deadline) break;
    reader_.Wait(std::min(std::chrono::duration_cast<std::chrono::milliseconds>(deadline - now),
                          std::chrono::milliseconds(100)));
    Poll();
  }
  return has_weights();
}

bool DiscriminatorFollower::alive() const { return reader_.MatchedWriters() > 0; }

double DiscriminatorFollower::age_s() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - last_).count();
}

std::string DiscriminatorFollower::Describe() const {
  if (!has_weights()) return fmt::format("no discriminator weights yet ({:.1f} s)", age_s());
  return fmt::format("discriminator v{}, {:.1f} s old{}", version_, age_s(),
                     alive() ? "" : ", server gone");
}

}  // namespace apprentice::shaping
