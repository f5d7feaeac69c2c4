// Sum-tree over a fixed number of slots: O(log n) update, O(log n) proportional sampling and
// prefix sums, for prioritized replay.
//
// Layout (why not the textbook 2n-node tree): leaves are floats grouped in blocks of kBlock;
// a binary tree of doubles sits over the block sums. That keeps the per-slot cost at ~4.4 bytes
// (the textbook tree of doubles costs 16), which matters for the replay memory target, while
// sums stay exact enough: every internal node is recomputed as left + right on update, so
// no error accumulates from incremental add/subtract.
//
// Invariants: every leaf is finite and ≥ 0; node(i) == node(2i) + node(2i+1); a block node is the
// (double) sum of its leaves. Sample() never returns a slot of weight 0.
// Thread-safety: none; the owning selector/table serialises access.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace apprentice::replay {

class SumTree {
 public:
  static constexpr size_t kBlock = 16;

  explicit SumTree(size_t capacity);

  size_t capacity() const { return capacity_; }
  // O(kBlock + log n). value must be finite and ≥ 0 (checked: Error(kInvalidArgument)).
  void Set(size_t slot, double value);
  // Slots [begin, end) all to value, each tree node recomputed once: what Set on each slot
  // gives, bit for bit, at O(end − begin + log n) (an insert sets a chunk's slots at once).
  void SetRange(size_t begin, size_t end, double value);
  double Get(size_t slot) const { return leaves_[slot]; }
  double Total() const { return nodes_[1]; }
  // Sum of slots [0, end). O(kBlock + log n).
  double PrefixSum(size_t end) const;
  // Sum of slots [begin, end).
  double RangeSum(size_t begin, size_t end) const { return PrefixSum(end) - PrefixSum(begin); }
  // The slot s with PrefixSum(s) ≤ mass < PrefixSum(s + 1), for mass in [0, Total()); mass
  // outside is clamped. Returns a slot of positive weight (requires Total() > 0). O(kBlock + log
  // n).
  size_t Find(double mass) const;
  void Clear();

 private:
  double BlockSum(size_t block) const;

  size_t capacity_;
  size_t num_blocks_;
  size_t base_;                // number of tree leaves (power of two ≥ num_blocks_)
  std::vector<float> leaves_;  // capacity_ rounded up to whole blocks
  std::vector<double> nodes_;  // 1-based heap: nodes_[base_ + b] is block b's sum
};

}  // namespace apprentice::replay
