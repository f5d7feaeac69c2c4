#include "core/nets/serialisation.h"

#include <fmt/format.h>

#include "core/common/error.h"

namespace apprentice::nets {

void CheckLayout(const Layout& expected, std::string_view layout, uint64_t layout_hash,
                 std::size_t size, std::string_view what) {
  const std::string text = expected.ToString();
  const bool ok = layout_hash == expected.Hash() && static_cast<int64_t>(size) == expected.size() &&
                  (layout.empty() || layout == text);
  if (ok) return;
  throw Error(ErrorCode::kLayoutMismatch,
              fmt::format("{}: layout mismatch: the network expects hash {:#018x}, {} floats:\n"
                          "{}but got hash {:#018x}, {} floats:\n{}",
                          what, expected.Hash(), expected.size(), text, layout_hash, size,
                          layout.empty() ? std::string_view("(no layout text)\n") : layout));
}

FlatWeights ExportWeights(const Parameters& p) {
  FlatWeights w;
  w.layout = p.layout().ToString();
  w.layout_hash = p.layout().Hash();
  w.values.assign(p.value_data(), p.value_data() + p.size());
  return w;
}

void ImportWeights(const FlatWeights& w, Parameters& p) {
  ImportWeights(w.layout, w.layout_hash, w.values, p);
}

void ImportWeights(std::string_view layout, uint64_t layout_hash, std::span<const float> values,
                   Parameters& p, std::string_view what) {
  CheckLayout(p.layout(), layout, layout_hash, values.size(), what);
  p.SetValues(values);
}

}  // namespace apprentice::nets
