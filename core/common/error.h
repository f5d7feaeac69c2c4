// The project's one error type. Library code throws apprentice::Error; process mains catch it
// once, print what() and exit with ExitCodeFor(code).
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>

namespace apprentice {

enum class ErrorCode {
  kInvalidArgument,  // a caller passed something impossible
  kConfig,           // a config file or override is bad; the message names file and field
  kDataFile,         // a data file (demos, model) is bad; the message names file and field
  kDds,              // the DDS middleware failed
  kTimeout,          // a blocking call ran out of time
  kLayoutMismatch,   // weights or a checkpoint do not fit the network
  kCorrupt,          // a checkpoint failed its checksum or is truncated
  kIo,               // the filesystem failed
  kModel,            // a MuJoCo model lacks what a task needs
  kInternal,         // a broken invariant: a bug
};

std::string_view ErrorCodeName(ErrorCode code);

// Exit codes of every apprentice program: 0 ok, 1 runtime failure, 2 usage or config error.
int ExitCodeFor(ErrorCode code);

class Error : public std::runtime_error {
 public:
  Error(ErrorCode code, const std::string& message) : std::runtime_error(message), code_(code) {}
  ErrorCode code() const { return code_; }

 private:
  ErrorCode code_;
};

}  // namespace apprentice
