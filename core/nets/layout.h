// The layout of a network's parameters: an ordered list of named tensors laid end to end in one
// flat float vector. Its text form ("name RxC" per line) travels with the weights (weights topics,
// checkpoints) and its FNV-1a hash lets a receiver reject weights of another network cheaply.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace apprentice::nets {

struct TensorSpec {
  std::string name;
  int rows = 0;
  int cols = 0;
  int64_t offset = 0;  // first float of the tensor in the flat vector
  int64_t size() const { return int64_t{rows} * cols; }
};

// Invariant: tensors are contiguous and in insertion order; names are unique.
class Layout {
 public:
  Layout();
  // Appends a rows x cols tensor (column-major) and returns its index. Throws
  // Error(kInvalidArgument) on a duplicate name or a non-positive shape.
  int Add(std::string name, int rows, int cols);
  // Appends every tensor of other, names prefixed with prefix.
  void Append(const Layout& other, std::string_view prefix);

  const std::vector<TensorSpec>& tensors() const { return tensors_; }
  const TensorSpec& tensor(int index) const { return tensors_.at(index); }
  int64_t size() const { return size_; }  // total floats
  // "name RxC\n" per tensor, e.g. "q.l0.w 256x14\nq.l0.b 256x1\n". Both are kept up to date by
  // Add, so the hot paths (Adam::Step, PolyakUpdate check hashes) never build strings.
  const std::string& ToString() const { return text_; }
  uint64_t Hash() const { return hash_; }  // Fnv1a64(ToString())

  bool operator==(const Layout& other) const {
    return hash_ == other.hash_ && text_ == other.text_;
  }

 private:
  std::vector<TensorSpec> tensors_;
  int64_t size_ = 0;
  std::string text_;
  uint64_t hash_;
};

}  // namespace apprentice::nets
