// The parameters of one network (a policy, a critic, ...): a Layout plus two flat float vectors,
// values and gradients, of layout().size() floats each. Every layer views its tensors in place
// (Eigen::Map), so optimisers, Polyak averaging, gradient clipping, serialisation and TRPO's
// flat-vector algebra are single passes over contiguous memory.
//
// Invariant: values and grads always have layout().size() floats; the layout never changes after
// construction. Copying a Parameters copies values and grads (that is how target networks are
// made). Gradients accumulate: Backward passes add into grads until ZeroGrad().
#pragma once

#include <span>

#include "core/nets/layout.h"
#include "core/nets/tensor.h"

namespace apprentice::nets {

class Parameters {
 public:
  Parameters() = default;
  explicit Parameters(Layout layout);

  const Layout& layout() const { return layout_; }
  int64_t size() const { return layout_.size(); }

  // Flat views, in layout order.
  VectorMap values() { return VectorMap(values_.data(), values_.size()); }
  ConstVectorMap values() const { return ConstVectorMap(values_.data(), values_.size()); }
  VectorMap grads() { return VectorMap(grads_.data(), grads_.size()); }
  ConstVectorMap grads() const { return ConstVectorMap(grads_.data(), grads_.size()); }
  float* value_data() { return values_.data(); }
  const float* value_data() const { return values_.data(); }
  float* grad_data() { return grads_.data(); }

  // One tensor of the layout (rows x cols, column-major), viewed in place.
  MatrixMap tensor(int index);
  ConstMatrixMap tensor(int index) const;
  MatrixMap grad(int index);

  void ZeroGrad() { grads_.setZero(); }
  // Flat copies for TRPO's line search and CG. Throw Error(kLayoutMismatch) on a wrong length.
  void SetValues(std::span<const float> flat);
  void SetGrads(std::span<const float> flat);

 private:
  Layout layout_;
  Vector values_;
  Vector grads_;
};

}  // namespace apprentice::nets
