// Importance-sampling exponent β annealed linearly from beta0 to 1 over anneal_batches sampled
// batches (Schaul et al.; DDPGfD implementations anneal 0.4 → 1). anneal_batches 0 means β = 1
// from the start. Stateless: the table passes its batch count. Thread-safe (immutable).
#pragma once

#include <cstdint>

namespace apprentice::replay {

class BetaSchedule {
 public:
  // Error(kInvalidArgument) unless 0 ≤ beta0 ≤ 1.
  BetaSchedule(double beta0, uint64_t anneal_batches);
  double operator()(uint64_t batches) const;
  double beta0() const { return beta0_; }
  uint64_t anneal_batches() const { return anneal_batches_; }

 private:
  double beta0_;
  uint64_t anneal_batches_;
};

}  // namespace apprentice::replay
