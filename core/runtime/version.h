// What a binary was built from: the project version (CMake's project(VERSION)), the git commit
// and whether the tree had uncommitted changes (cmake/GitInfo.cmake, refreshed at every build),
// and the build settings. Every binary prints it with --version (ParseCommandLine adds the flag).
#pragma once

#include <string>

namespace apprentice::runtime {

struct BuildInfo {
  std::string version;     // "0.1.0"
  std::string git_commit;  // full hash, or "unknown" outside a git checkout
  std::string git_short;   // first 7 characters of it
  bool git_dirty = false;  // tracked files differed from the commit at build time
  std::string build_type;  // CMAKE_BUILD_TYPE
  std::string compiler;    // "GNU 12.2.0"
  std::string march;       // APPRENTICE_MARCH (empty: the compiler's default)
};

const BuildInfo& Build();

// "0.1.0 (git 270a06e)" or "0.1.0 (git 270a06e, dirty)".
std::string VersionString();

}  // namespace apprentice::runtime
