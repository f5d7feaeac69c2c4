// Min-tree over a fixed number of slots: O(log n) update and range minimum, used for the
// importance-weight normaliser (max weight = weight of the minimum-probability item).
// Same blocked layout as SumTree (float leaves in blocks of 16, a binary tree of block minima):
// about 4.5 bytes per slot. Empty slots hold +inf, so they never win the minimum.
//
// Invariants: node(i) == min(node(2i), node(2i+1)); a block node is the min of its leaves.
// Thread-safety: none; the owning selector/table serialises access.
#pragma once

#include <cstddef>
#include <limits>
#include <vector>

namespace apprentice::replay {

class MinTree {
 public:
  static constexpr size_t kBlock = 16;
  static constexpr float kEmpty = std::numeric_limits<float>::infinity();

  explicit MinTree(size_t capacity);

  size_t capacity() const { return capacity_; }
  // O(kBlock + log n). kEmpty marks a slot as absent.
  void Set(size_t slot, float value);
  // Slots [begin, end) all to value, each tree node recomputed once (as Set on each slot).
  void SetRange(size_t begin, size_t end, float value);
  float Get(size_t slot) const { return leaves_[slot]; }
  float Min() const { return nodes_[1]; }
  // Minimum over slots [begin, end); kEmpty when all are absent. O(kBlock + log n).
  float RangeMin(size_t begin, size_t end) const;
  void Clear();

 private:
  float BlockMin(size_t block) const;

  size_t capacity_;
  size_t num_blocks_;
  size_t base_;
  std::vector<float> leaves_;
  std::vector<float> nodes_;
};

}  // namespace apprentice::replay
