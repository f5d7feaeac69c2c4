#include "core/nets/layout.h"

#include <fmt/format.h>

#include "core/common/config.h"
#include "core/common/error.h"

namespace apprentice::nets {

int Layout::Add(std::string name, int rows, int cols) {
  if (rows <= 0 || cols <= 0) {
    throw Error(ErrorCode::kInvalidArgument,
                fmt::format("layout: tensor '{}' has shape {}x{}", name, rows, cols));
  }
  for (const TensorSpec& t : tensors_) {
    if (t.name == name) {
      throw Error(ErrorCode::kInvalidArgument, fmt::format("layout: duplicate tensor '{}'", name));
    }
  }
  text_ += fmt::format("{} {}x{}\n", name, rows, cols);
  hash_ = Fnv1a64(text_);
  tensors_.push_back(TensorSpec{std::move(name), rows, cols, size_});
  size_ += tensors_.back().size();
  return static_cast<int>(tensors_.size()) - 1;
}

void Layout::Append(const Layout& other, std::string_view prefix) {
  for (const TensorSpec& t : other.tensors_) Add(std::string(prefix) + t.name, t.rows, t.cols);
}

Layout::Layout() : hash_(Fnv1a64("")) {}

}  // namespace apprentice::nets
