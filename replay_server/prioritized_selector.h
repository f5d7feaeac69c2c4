// Proportional prioritized selection (Schaul et al.): P(i) = p_i^α / Σ_k p_k^α.
// A SumTree gives sampling and masses, a MinTree the minimum weight for the importance-weight
// normaliser. α = 0 is uniform over present items; α is fixed for the selector's lifetime.
//
// Cost: Insert/Update/Delete/Sample/Mass/MinWeight O(log n); ~9 bytes per slot.
// Thread-safety: none (see selector.h).
#pragma once

#include "replay_server/min_tree.h"
#include "replay_server/selector.h"
#include "replay_server/sum_tree.h"

namespace apprentice::replay {

class PrioritizedSelector : public Selector {
 public:
  // Error(kInvalidArgument) unless 0 ≤ alpha ≤ 1 and capacity > 0.
  PrioritizedSelector(size_t capacity, double alpha);

  void Insert(size_t slot, double priority) override;
  void Update(size_t slot, double priority) override;
  void Delete(size_t slot) override;
  void Clear() override;
  void InsertRange(size_t begin, size_t end, double priority) override;
  double Weight(size_t slot) const override { return sum_.Get(slot); }
  double Mass(size_t begin, size_t end) const override { return sum_.RangeSum(begin, end); }
  double MinWeight(size_t begin, size_t end) const override;
  size_t Sample(size_t begin, size_t end, double u) const override;
  std::string name() const override { return "prioritized"; }

  double alpha() const { return alpha_; }
  // p^α, with a floor so that a present item never has weight 0 (it would become unsampleable
  // and make its importance weight infinite).
  double ToWeight(double priority) const;

 private:
  double alpha_;
  SumTree sum_;
  MinTree min_;
};

}  // namespace apprentice::replay
