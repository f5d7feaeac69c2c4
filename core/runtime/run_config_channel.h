// The run config topic: the launcher (or learner) publishes the run's whole YAML config, so a
// process started with only --run and a DDS profile learns the task, shapes and hyperparameters.
#pragma once

#include <chrono>
#include <memory>
#include <optional>

#include "core/common/config.h"
#include "core/dds/node.h"
#include "core/dds/writer.h"

namespace apprentice::runtime {

// Keeps publishing the newest config for late joiners (TRANSIENT_LOCAL): keep it alive for
// the life of the run.
class RunConfigPublisher {
 public:
  explicit RunConfigPublisher(dds::Node& node);
  void Publish(const Config& config);

 private:
  dds::Writer<dds::RunConfig> writer_;
  uint64_t version_ = 0;
};

// Waits up to timeout for the run config of node's run. nullopt on timeout; a malformed sample
// is skipped (and logged), never loaded.
std::optional<Config> WaitForRunConfig(dds::Node& node, std::chrono::milliseconds timeout);

}  // namespace apprentice::runtime
