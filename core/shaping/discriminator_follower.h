// Follows the discriminator server's weights topic (KEEP_LAST 1, TRANSIENT_LOCAL) for a learner:
// Poll() takes whatever arrived without blocking and loads the newest version into the model.
// When the discriminator process dies its writer disappears, but the follower keeps the last
// weights it loaded, so training goes on with them; alive() turns false and age_s() grows, which
// the learner reports as a warning on its stats topic. New weights from a restarted server (a new
// incarnation, versions starting again) are taken as soon as they arrive.
//
// Malformed samples, samples of another run and weights of another layout are rejected and
// counted (rejected()), never loaded. Not thread-safe: one thread polls.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

#include "core/dds/node.h"
#include "core/dds/reader.h"
#include "core/dds/validation.h"
#include "core/shaping/discriminator_model.h"

namespace apprentice::shaping {

struct FollowerOptions {
  double stale_after_s = 30.0;  // no new weights for this long counts as stale
};

class DiscriminatorFollower {
 public:
  // model: the network the weights are loaded into (kept by the caller, outlives the follower).
  DiscriminatorFollower(dds::Node& node, DiscriminatorModel& model, FollowerOptions options = {},
                        dds::RejectCounters* rejects = nullptr);

  // Takes every waiting sample; loads the newest valid one. True when new weights were loaded.
  bool Poll();
  // Poll(), and logs what a learner's operator needs to know: the first weights (shaping starts),
  // the weights turning stale (training goes on with them) and the server coming back.
  bool PollAndLog();
  // Waits up to timeout for the first weights (polling); true once some are loaded.
  bool WaitForFirst(std::chrono::milliseconds timeout);

  bool has_weights() const { return loads_ > 0; }
  uint64_t version() const { return version_; }
  uint64_t updates() const { return updates_; }  // the server's update count of those weights
  uint64_t loads() const { return loads_; }
  uint64_t rejected() const { return validator_.rejected(); }
  // Whether a discriminator writer is matched right now.
  bool alive() const;
  // Seconds since the last new weights (since construction when none yet).
  double age_s() const;
  // Weights loaded but the server is gone or silent for longer than stale_after_s.
  bool stale() const { return has_weights() && (!alive() || age_s() > options_.stale_after_s); }
  // A one-line description for logs ("v12, 3.2 s old, server gone").
  std::string Describe() const;

 private:
  dds::Reader<dds::DiscriminatorWeights> reader_;
  dds::Validator<dds::DiscriminatorWeights> validator_;
  DiscriminatorModel& model_;
  FollowerOptions options_;
  uint64_t version_ = 0, updates_ = 0, loads_ = 0, incarnation_ = 0;
  bool warned_stale_ = false;
  std::chrono::steady_clock::time_point last_;
};

}  // namespace apprentice::shaping
