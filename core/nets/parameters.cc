#include "core/nets/parameters.h"

#include <fmt/format.h>

#include "core/common/error.h"

namespace apprentice::nets {
namespace {

void CheckLength(const Layout& layout, std::size_t got, const char* what) {
  if (static_cast<int64_t>(got) != layout.size()) {
    throw Error(ErrorCode::kLayoutMismatch,
                fmt::format("parameters: {} has {} floats, the layout (hash {:#018x}) has {}:\n{}",
                            what, got, layout.Hash(), layout.size(), layout.ToString()));
  }
}

}  // namespace

Parameters::Parameters(Layout layout)
    : layout_(std::move(layout)),
      values_(Vector::Zero(layout_.size())),
      grads_(Vector::Zero(layout_.size())) {}

MatrixMap Parameters::tensor(int index) {
  const TensorSpec& t = layout_.tensor(index);
  return MatrixMap(values_.data() + t.offset, t.rows, t.cols);
}

ConstMatrixMap Parameters::tensor(int index) const {
  const TensorSpec& t = layout_.tensor(index);
  return ConstMatrixMap(values_.data() + t.offset, t.rows, t.cols);
}

MatrixMap Parameters::grad(int index) {
  const TensorSpec& t = layout_.tensor(index);
  return MatrixMap(grads_.data() + t.offset, t.rows, t.cols);
}

void Parameters::SetValues(std::span<const float> flat) {
  CheckLength(layout_, flat.size(), "a flat value vector");
  values_ = ConstVectorMap(flat.data(), flat.size());
}

void Parameters::SetGrads(std::span<const float> flat) {
  CheckLength(layout_, flat.size(), "a flat gradient vector");
  grads_ = ConstVectorMap(flat.data(), flat.size());
}

}  // namespace apprentice::nets
