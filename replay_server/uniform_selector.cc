#include "replay_server/uniform_selector.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/common/error.h"

namespace apprentice::replay {

UniformSelector::UniformSelector(size_t capacity) : tree_(capacity) {}

void UniformSelector::Insert(size_t slot, double /*priority*/) { tree_.Set(slot, 1.0); }

void UniformSelector::Update(size_t /*slot*/, double /*priority*/) {
  // Priorities do not change uniform selection.
}

void UniformSelector::Delete(size_t slot) { tree_.Set(slot, 0.0); }

void UniformSelector::Clear() { tree_.Clear(); }

double UniformSelector::MinWeight(size_t begin, size_t end) const {
  return Mass(begin, end) > 0.0 ? 1.0 : std::numeric_limits<double>::infinity();
}

size_t UniformSelector::Sample(size_t begin, size_t end, double u) const {
  const double lo = tree_.PrefixSum(begin);
  const double mass = tree_.PrefixSum(end) - lo;
  if (!(mass > 0.0)) throw Error(ErrorCode::kInternal, "uniform selector: empty range");
  // Counts are integers: pick the k-th present slot exactly.
  const double k = std::floor(u * mass);
  return tree_.Find(lo + std::min(k, mass - 1.0) + 0.5);
}

}  // namespace apprentice::replay
