// Uniform selection over present items: every present slot has weight 1. Implemented over a
// SumTree of 0/1 weights (4.4 bytes per slot; O(log n) sampling over any slot range, arbitrary
// deletes) rather than Reverb's vector + hash map (16+ bytes per item).
//
// Thread-safety: none (see selector.h).
#pragma once

#include "replay_server/selector.h"
#include "replay_server/sum_tree.h"

namespace apprentice::replay {

class UniformSelector : public Selector {
 public:
  explicit UniformSelector(size_t capacity);

  void Insert(size_t slot, double priority) override;
  void Update(size_t slot, double priority) override;
  void Delete(size_t slot) override;
  void Clear() override;
  void InsertRange(size_t begin, size_t end, double /*priority*/) override {
    tree_.SetRange(begin, end, 1.0);
  }
  double Weight(size_t slot) const override { return tree_.Get(slot); }
  double Mass(size_t begin, size_t end) const override { return tree_.RangeSum(begin, end); }
  double MinWeight(size_t begin, size_t end) const override;
  size_t Sample(size_t begin, size_t end, double u) const override;
  std::string name() const override { return "uniform"; }

 private:
  SumTree tree_;
};

}  // namespace apprentice::replay
