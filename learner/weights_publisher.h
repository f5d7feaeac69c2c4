// Publishes versioned policy weights on the policy weights topic (KEEP_LAST 1, TRANSIENT_LOCAL:
// a late-joining actor gets the newest at once). The layout text and hash are those of
// nets::ExportWeights, so actors built from the same core/policy config accept them; the
// observation normaliser travels with them when the policy normalises observations.
// Every learner family publishes through it. Not thread-safe (one writer).
#pragma once

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "core/dds/node.h"
#include "core/dds/writer.h"
#include "core/nets/normaliser.h"
#include "core/nets/parameters.h"

namespace apprentice::learner {

class WeightsPublisher {
 public:
  WeightsPublisher(dds::Node& node, std::string algorithm);
  // obs_stats may be null (no normalisation). Returns false when flow control timed out.
  bool Publish(const nets::Parameters& policy, const nets::NormaliserState* obs_stats,
               uint64_t version, uint64_t learner_updates, uint64_t env_steps);
  uint64_t published() const { return published_; }
  // Waits until every matched actor acknowledged the newest weights; false on timeout.
  bool WaitForAcks(std::chrono::milliseconds timeout) const { return writer_.WaitForAcks(timeout); }

 private:
  dds::Writer<dds::PolicyWeights> writer_;
  std::string algorithm_;
  std::vector<float> values_, mean_, var_;
  uint64_t published_ = 0;
};

}  // namespace apprentice::learner
