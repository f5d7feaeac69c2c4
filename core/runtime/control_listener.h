// Receives control commands (pause, resume, checkpoint, stop) addressed to this process:
// target "" (everyone), this process's role ("actor", "learner", ...) or its sender id.
#pragma once

#include <string>
#include <vector>

#include "core/dds/node.h"
#include "core/dds/reader.h"
#include "core/dds/validation.h"

namespace apprentice::runtime {

enum class Command { kPause, kResume, kCheckpoint, kStop };

// Poll() never blocks. Not thread-safe.
class ControlListener {
 public:
  ControlListener(dds::Node& node, std::string role, dds::RejectCounters* rejects = nullptr);
  // Commands for this process that arrived since the last call, oldest first.
  std::vector<Command> Poll();

 private:
  dds::Reader<dds::Control> reader_;
  dds::Validator<dds::Control> validator_;
  std::string role_;
  std::string sender_id_;
};

const char* CommandName(Command command);

}  // namespace apprentice::runtime
