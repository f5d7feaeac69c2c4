#include "replay_server/beta_schedule.h"

#include <algorithm>
#include <string>

#include "core/common/error.h"

namespace apprentice::replay {

BetaSchedule::BetaSchedule(double beta0, uint64_t anneal_batches)
    : beta0_(beta0), anneal_batches_(anneal_batches) {
  if (!(beta0 >= 0.0 && beta0 <= 1.0)) {
    throw Error(ErrorCode::kInvalidArgument,
                "beta schedule: beta0 must be in [0, 1], got " + std::to_string(beta0));
  }
}

double BetaSchedule::operator()(uint64_t batches) const {
  if (anneal_batches_ == 0) return 1.0;
  const double progress =
      std::min(1.0, static_cast<double>(batches) / static_cast<double>(anneal_batches_));
  return beta0_ + (1.0 - beta0_) * progress;
}

}  // namespace apprentice::replay
