#include "core/runtime/control_listener.h"

#include <spdlog/spdlog.h>

#include "core/dds/sequence.h"

namespace apprentice::runtime {

ControlListener::ControlListener(dds::Node& node, std::string role, dds::RejectCounters* rejects)
    : reader_(node),
      validator_(node.run_id(), {}, rejects),
      role_(std::move(role)),
      sender_id_(node.sender_id()) {}

std::vector<Command> ControlListener::Poll() {
  std::vector<Command> out;
  reader_.TakeValid(validator_, [&](const dds::Control& c) {
    const std::string_view target = dds::GetString(c.target);
    if (!target.empty() && target != role_ && target != sender_id_) return;
    // Who sent it, in every process that obeys: without DDS Security anyone on the partition can
    // (README, Security), and the launcher reads this line to tell a stop command from a crash.
    const char* name = c.command == apprentice_msg_CONTROL_PAUSE    ? "pause"
                       : c.command == apprentice_msg_CONTROL_RESUME ? "resume"
                       : c.command == apprentice_msg_CONTROL_STOP   ? "stop"
                                                                    : "checkpoint";
    spdlog::info("control command {} from sender '{}'", name, dds::GetString(c.header.sender_id));
    switch (c.command) {
      case apprentice_msg_CONTROL_PAUSE: out.push_back(Command::kPause); break;
      case apprentice_msg_CONTROL_RESUME: out.push_back(Command::kResume); break;
      case apprentice_msg_CONTROL_CHECKPOINT: out.push_back(Command::kCheckpoint); break;
      case apprentice_msg_CONTROL_STOP: out.push_back(Command::kStop); break;
    }
  });
  return out;
}

const char* CommandName(Command command) {
  switch (command) {
    case Command::kPause: return "pause";
    case Command::kResume: return "resume";
    case Command::kCheckpoint: return "checkpoint";
    case Command::kStop: return "stop";
  }
  return "?";
}

}  // namespace apprentice::runtime
