// The one place where Cyclone return codes become apprentice::Error.
#pragma once

#include <string>
#include <string_view>

#include <dds/dds.h>

#include "core/common/error.h"

namespace apprentice::dds {

// Returns rc when it is not an error (>= 0, e.g. an entity handle or a count); throws
// Error(kDds, "<what>: <Cyclone's text>") otherwise.
inline dds_return_t CheckDds(dds_return_t rc, std::string_view what) {
  if (rc < 0) {
    throw Error(ErrorCode::kDds, std::string(what) + ": " + dds_strretcode(rc));
  }
  return rc;
}

}  // namespace apprentice::dds
