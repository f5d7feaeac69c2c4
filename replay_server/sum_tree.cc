#include "replay_server/sum_tree.h"

#include <cmath>
#include <string>

#include "core/common/error.h"

namespace apprentice::replay {

SumTree::SumTree(size_t capacity) : capacity_(capacity) {
  if (capacity == 0) throw Error(ErrorCode::kInvalidArgument, "SumTree: capacity must be > 0");
  num_blocks_ = (capacity + kBlock - 1) / kBlock;
  base_ = 1;
  while (base_ < num_blocks_) base_ *= 2;
  leaves_.assign(num_blocks_ * kBlock, 0.0f);
  nodes_.assign(2 * base_, 0.0);
}

double SumTree::BlockSum(size_t block) const {
  double sum = 0.0;
  const float* leaf = leaves_.data() + block * kBlock;
  for (size_t i = 0; i < kBlock; ++i) sum += leaf[i];
  return sum;
}

void SumTree::Set(size_t slot, double value) {
  if (slot >= capacity_) {
    throw Error(ErrorCode::kInvalidArgument, "SumTree: slot " + std::to_string(slot) +
                                                 " out of range " + std::to_string(capacity_));
  }
  if (!(value >= 0.0) || !std::isfinite(value)) {
    throw Error(ErrorCode::kInvalidArgument,
                "SumTree: weight must be finite and >= 0, got " + std::to_string(value));
  }
  leaves_[slot] = static_cast<float>(value);
  const size_t block = slot / kBlock;
  size_t node = base_ + block;
  nodes_[node] = BlockSum(block);
  for (node /= 2; node >= 1; node /= 2) nodes_[node] = nodes_[2 * node] + nodes_[2 * node + 1];
}

void SumTree::SetRange(size_t begin, size_t end, double value) {
  if (begin > end || end > capacity_) {
    throw Error(ErrorCode::kInvalidArgument, "SumTree: range [" + std::to_string(begin) + ", " +
                                                 std::to_string(end) + ") out of range " +
                                                 std::to_string(capacity_));
  }
  if (!(value >= 0.0) || !std::isfinite(value)) {
    throw Error(ErrorCode::kInvalidArgument,
                "SumTree: weight must be finite and >= 0, got " + std::to_string(value));
  }
  if (begin == end) return;
  std::fill(leaves_.begin() + static_cast<std::ptrdiff_t>(begin),
            leaves_.begin() + static_cast<std::ptrdiff_t>(end), static_cast<float>(value));
  size_t lo = base_ + begin / kBlock, hi = base_ + (end - 1) / kBlock;  // inclusive
  for (size_t node = lo; node <= hi; ++node) nodes_[node] = BlockSum(node - base_);
  while (lo > 1) {
    lo /= 2;
    hi /= 2;
    for (size_t node = lo; node <= hi; ++node)
      nodes_[node] = nodes_[2 * node] + nodes_[2 * node + 1];
  }
}

double SumTree::PrefixSum(size_t end) const {
  if (end >= capacity_) return Total();
  const size_t block = end / kBlock;
  double sum = 0.0;
  // Whole blocks before `block`: walk up, adding left siblings.
  for (size_t node = base_ + block; node > 1; node /= 2) {
    if (node & 1) sum += nodes_[node - 1];
  }
  const float* leaf = leaves_.data() + block * kBlock;
  for (size_t i = 0; i < end - block * kBlock; ++i) sum += leaf[i];
  return sum;
}

size_t SumTree::Find(double mass) const {
  if (mass < 0.0) mass = 0.0;
  size_t node = 1;
  while (node < base_) {
    const double left = nodes_[2 * node];
    // Go right only when the right side has weight: rounding must never lead into zeros.
    if (mass < left || nodes_[2 * node + 1] <= 0.0) {
      node = 2 * node;
    } else {
      mass -= left;
      node = 2 * node + 1;
    }
  }
  const size_t block = node - base_;
  const float* leaf = leaves_.data() + block * kBlock;
  size_t last_positive = kBlock;
  for (size_t i = 0; i < kBlock; ++i) {
    if (leaf[i] <= 0.0f) continue;
    last_positive = i;
    if (mass < leaf[i]) return block * kBlock + i;
    mass -= leaf[i];
  }
  // Rounding carried the mass past the block's last positive leaf.
  if (last_positive == kBlock) {
    throw Error(ErrorCode::kInternal, "SumTree::Find on an empty tree");
  }
  return block * kBlock + last_positive;
}

void SumTree::Clear() {
  std::fill(leaves_.begin(), leaves_.end(), 0.0f);
  std::fill(nodes_.begin(), nodes_.end(), 0.0);
}

}  // namespace apprentice::replay
