// The one content check of a trajectory chunk: whether its arrays describe a well-formed piece
// of trajectory (lengths, dimensions, finite values, step flags, boundaries). Every receiver of
// the trajectory topic runs it through core/dds's CheckContent(TrajectoryChunk), and every replay
// table runs it again on insert (tables are also fed directly, by tests and benchmarks). Header
// checks (run id, sequence numbers, duplicates) belong to core/dds/validation.h.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "core/replay/chunk_view.h"

namespace apprentice::replay {

// Why a chunk was rejected: the validation's reasons, then the reasons only a replay table has
// (counted per reason in its stats, in this order, in the replay checkpoint too). core/dds maps
// the validation's reasons onto its own topic-level RejectReason.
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

struct ChunkLimits {
  uint32_t obs_dim = 0;  // the dimension a chunk must have; 0: any in [1, max_dim]
  uint32_t act_dim = 0;
  uint32_t max_dim = 4096;
  uint32_t max_steps = 4096;
};

// nullopt when the chunk is well formed. O(num_steps × (obs_dim + act_dim)).
std::optional<ChunkRejection> ValidateChunk(const ChunkView& chunk, const ChunkLimits& limits);

}  // namespace apprentice::replay
