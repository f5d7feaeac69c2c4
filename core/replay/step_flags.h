// The per-step flags of a trajectory chunk (proto/trajectory.idl: kStepFirst, kStepTerminated,
// kStepTruncated) as C++ constants, so code without DDS (the replay tables, the on-policy
// rollouts) uses the same names as the wire. core/dds/validation.cc checks at compile time that
// they equal the IDL's values.
#pragma once

#include <cstdint>

namespace apprentice::replay::step_flags {

inline constexpr uint8_t kFirst = 1;       // first step of an episode (observation from reset)
inline constexpr uint8_t kTerminated = 2;  // the episode terminated after this step: no bootstrap
inline constexpr uint8_t kTruncated = 4;   // cut by a time limit: bootstrap from the next obs
inline constexpr uint8_t kWireMask = kFirst | kTerminated | kTruncated;  // every wire bit
inline constexpr uint8_t kEnd = kTerminated | kTruncated;                // an episode ends here

}  // namespace apprentice::replay::step_flags
