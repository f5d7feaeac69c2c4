#include "core/runtime/resume.h"

#include <spdlog/spdlog.h>

#include <filesystem>

#include "core/common/error.h"

namespace apprentice::runtime {

bool ResumeFrom(const std::string& path, const std::string& role, bool allow_fresh,
                const std::function<void()>& restore) {
  if (path.empty() || !std::filesystem::exists(path)) {
    const std::string what = "--resume: no " + role + " checkpoint at '" + path + "'";
    if (!allow_fresh) {
      throw Error(ErrorCode::kConfig,
                  what + " (give --allow-fresh to start the " + role + " fresh)");
    }
    spdlog::warn("{}; --allow-fresh: starting fresh", what);
    return false;
  }
  try {
    restore();
  } catch (const Error& e) {
    const std::string what =
        "--resume: cannot restore the " + role + " from '" + path + "': " + e.what();
    // Only a file that fails its checksum or is cut short is skipped: those fail before any
    // state is restored. A valid checkpoint that does not fit the config is always an error.
    const bool unreadable = e.code() == ErrorCode::kCorrupt || e.code() == ErrorCode::kIo;
    if (!allow_fresh || !unreadable) throw Error(ErrorCode::kDataFile, what);
    spdlog::warn("{}; --allow-fresh: starting fresh", what);
    return false;
  }
  return true;
}

}  // namespace apprentice::runtime
