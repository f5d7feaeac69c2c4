// The environments' random source: xoshiro256** seeded through SplitMix64, with our own
// uniform and normal draws so trajectories are identical across standard libraries.
#pragma once

#include <cstdint>

namespace apprentice::envs {

// A small, fast generator. Invariant: the whole future sequence is a function of the seed.
class Rng {
 public:
  explicit Rng(uint64_t seed = 0) { Seed(seed); }
  void Seed(uint64_t seed);
  uint64_t Next();
  // Uniform in [lo, hi).
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Unit(); }
  // Standard normal (Box–Muller; one draw per call, the sibling is discarded for simplicity).
  double Normal();

 private:
  double Unit() { return static_cast<double>(Next() >> 11) * 0x1.0p-53; }
  uint64_t s_[4] = {};
};

// Mixes a and b into a well-spread 64-bit value: for per-env and per-episode seeds.
uint64_t MixSeed(uint64_t a, uint64_t b);

}  // namespace apprentice::envs
