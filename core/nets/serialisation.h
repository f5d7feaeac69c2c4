// Weights on the wire and in checkpoints: a flat float vector plus the layout text and its hash
// (proto/weights.idl carries exactly these three). Loading checks hash, text and length, and a
// mismatch throws Error(kLayoutMismatch) naming both layouts, so a learner's weights are never
// loaded into an actor built with other widths.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/nets/parameters.h"

namespace apprentice::nets {

struct FlatWeights {
  std::string layout;        // Layout::ToString()
  uint64_t layout_hash = 0;  // Layout::Hash()
  std::vector<float> values;
};

FlatWeights ExportWeights(const Parameters& p);
// Throws Error(kLayoutMismatch) unless w was exported from a network of p's layout.
void ImportWeights(const FlatWeights& w, Parameters& p);
// The same from the fields of a received message. An empty layout text is allowed (the hash and
// length are still checked); what names the source in the message ("PolicyWeights sample", ...).
void ImportWeights(std::string_view layout, uint64_t layout_hash, std::span<const float> values,
                   Parameters& p, std::string_view what = "weights");

// Throws Error(kLayoutMismatch) unless the (layout text, hash, size) triple describes expected.
void CheckLayout(const Layout& expected, std::string_view layout, uint64_t layout_hash,
                 std::size_t size, std::string_view what);

}  // namespace apprentice::nets
