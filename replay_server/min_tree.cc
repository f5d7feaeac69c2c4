#include "replay_server/min_tree.h"

#include <algorithm>
#include <string>

#include "core/common/error.h"

namespace apprentice::replay {

MinTree::MinTree(size_t capacity) : capacity_(capacity) {
  if (capacity == 0) throw Error(ErrorCode::kInvalidArgument, "MinTree: capacity must be > 0");
  num_blocks_ = (capacity + kBlock - 1) / kBlock;
  base_ = 1;
  while (base_ < num_blocks_) base_ *= 2;
  leaves_.assign(num_blocks_ * kBlock, kEmpty);
  nodes_.assign(2 * base_, kEmpty);
}

float MinTree::BlockMin(size_t block) const {
  const float* leaf = leaves_.data() + block * kBlock;
  return *std::min_element(leaf, leaf + kBlock);
}

void MinTree::Set(size_t slot, float value) {
  if (slot >= capacity_) {
    throw Error(ErrorCode::kInvalidArgument, "MinTree: slot " + std::to_string(slot) +
                                                 " out of range " + std::to_string(capacity_));
  }
  leaves_[slot] = value;
  const size_t block = slot / kBlock;
  size_t node = base_ + block;
  nodes_[node] = BlockMin(block);
  for (node /= 2; node >= 1; node /= 2) {
    nodes_[node] = std::min(nodes_[2 * node], nodes_[2 * node + 1]);
  }
}

void MinTree::SetRange(size_t begin, size_t end, float value) {
  if (begin > end || end > capacity_) {
    throw Error(ErrorCode::kInvalidArgument, "MinTree: range [" + std::to_string(begin) + ", " +
                                                 std::to_string(end) + ") out of range " +
                                                 std::to_string(capacity_));
  }
  if (begin == end) return;
  std::fill(leaves_.begin() + static_cast<std::ptrdiff_t>(begin),
            leaves_.begin() + static_cast<std::ptrdiff_t>(end), value);
  size_t lo = base_ + begin / kBlock, hi = base_ + (end - 1) / kBlock;  // inclusive
  for (size_t node = lo; node <= hi; ++node) nodes_[node] = BlockMin(node - base_);
  while (lo > 1) {
    lo /= 2;
    hi /= 2;
    for (size_t node = lo; node <= hi; ++node) {
      nodes_[node] = std::min(nodes_[2 * node], nodes_[2 * node + 1]);
    }
  }
}

float MinTree::RangeMin(size_t begin, size_t end) const {
  end = std::min(end, capacity_);
  if (begin >= end) return kEmpty;
  float result = kEmpty;
  const size_t first_block = begin / kBlock;
  const size_t last_block = (end - 1) / kBlock;
  if (first_block == last_block) {
    for (size_t s = begin; s < end; ++s) result = std::min(result, leaves_[s]);
    return result;
  }
  for (size_t s = begin; s < (first_block + 1) * kBlock; ++s) result = std::min(result, leaves_[s]);
  for (size_t s = last_block * kBlock; s < end; ++s) result = std::min(result, leaves_[s]);
  // Whole blocks strictly between: the standard bottom-up range walk over [lo, hi).
  size_t lo = base_ + first_block + 1;
  size_t hi = base_ + last_block;
  while (lo < hi) {
    if (lo & 1) result = std::min(result, nodes_[lo++]);
    if (hi & 1) result = std::min(result, nodes_[--hi]);
    lo /= 2;
    hi /= 2;
  }
  return result;
}

void MinTree::Clear() {
  std::fill(leaves_.begin(), leaves_.end(), kEmpty);
  std::fill(nodes_.begin(), nodes_.end(), kEmpty);
}

}  // namespace apprentice::replay
