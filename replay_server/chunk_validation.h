// Content validation of a received trajectory chunk before any table stores it. Header checks
// (run id, sequence numbers, duplicates) belong to core/dds/validation.h; this is about whether
// the arrays describe a well-formed piece of trajectory for this table's dimensions.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "core/replay/chunk_view.h"

namespace apprentice::replay {

// Why an insert was rejected; counted per reason in the table stats.
enum class RejectReason : int {
  kEmpty = 0,    // num_steps == 0
  kTooLong,      // num_steps above the table's limit
  kDims,         // obs_dim/act_dim differ from the table's
  kSizes,        // an array's length does not match num_steps and the dims
  kNonFinite,    // NaN or inf in observations, actions, rewards, log-probs
  kFlags,        // unknown flag bits, or kFirst not right after an episode end
  kBoundaries,   // boundary_steps unsorted, out of range, or missing an end or the last step
  kEvaluation,   // evaluation chunks are not training data for this table
  kRateLimited,  // the rate limiter did not admit the insert within its timeout
  kClosed,       // the table was closed
  kCount
};
inline constexpr int kNumRejectReasons = static_cast<int>(RejectReason::kCount);

const char* RejectReasonName(RejectReason reason);

struct ChunkRejection {
  RejectReason reason;
  std::string message;
};

// nullopt when the chunk is well formed. O(num_steps × (obs_dim + act_dim)).
std::optional<ChunkRejection> ValidateChunk(const ChunkView& chunk, uint32_t obs_dim,
                                            uint32_t act_dim, uint32_t max_steps);

}  // namespace apprentice::replay
