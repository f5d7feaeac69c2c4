#include "core/runtime/version.h"

#include "apprentice/git_info.h"  // generated into the build tree by cmake/GitInfo.cmake

namespace apprentice::runtime {

const BuildInfo& Build() {
  static const BuildInfo info{
      APPRENTICE_VERSION,    APPRENTICE_GIT_COMMIT, APPRENTICE_GIT_SHORT, APPRENTICE_GIT_DIRTY != 0,
      APPRENTICE_BUILD_TYPE, APPRENTICE_COMPILER,   APPRENTICE_MARCH_FLAG};
  return info;
}

std::string VersionString() {
  const BuildInfo& b = Build();
  return b.version + " (git " + b.git_short + (b.git_dirty ? ", dirty)" : ")");
}

}  // namespace apprentice::runtime
