#include "replay_server/prioritized_selector.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/common/error.h"

namespace apprentice::replay {
namespace {
// Smallest weight a present item gets; far below any ε the learner adds.
constexpr double kMinWeight = 1e-12;
}  // namespace

PrioritizedSelector::PrioritizedSelector(size_t capacity, double alpha)
    : alpha_(alpha), sum_(capacity), min_(capacity) {
  if (!(alpha >= 0.0 && alpha <= 1.0)) {
    throw Error(ErrorCode::kInvalidArgument,
                "prioritized selector: alpha must be in [0, 1], got " + std::to_string(alpha));
  }
}

double PrioritizedSelector::ToWeight(double priority) const {
  if (!std::isfinite(priority) || priority < 0.0) {
    throw Error(
        ErrorCode::kInvalidArgument,
        "prioritized selector: priority must be finite and >= 0, got " + std::to_string(priority));
  }
  const double w = alpha_ == 0.0 ? 1.0 : std::pow(priority, alpha_);
  // Float leaves: keep within float range too.
  return std::clamp(w, kMinWeight, static_cast<double>(std::numeric_limits<float>::max()) / 4);
}

void PrioritizedSelector::Insert(size_t slot, double priority) { Update(slot, priority); }

void PrioritizedSelector::Update(size_t slot, double priority) {
  const double w = ToWeight(priority);
  sum_.Set(slot, w);
  // The min-tree holds exactly the value the sum-tree stores (float), so P(i)/P_min is exact.
  min_.Set(slot, static_cast<float>(w));
}

void PrioritizedSelector::InsertRange(size_t begin, size_t end, double priority) {
  const double w = ToWeight(priority);
  sum_.SetRange(begin, end, w);
  min_.SetRange(begin, end, static_cast<float>(w));
}

void PrioritizedSelector::Delete(size_t slot) {
  sum_.Set(slot, 0.0);
  min_.Set(slot, MinTree::kEmpty);
}

void PrioritizedSelector::Clear() {
  sum_.Clear();
  min_.Clear();
}

double PrioritizedSelector::MinWeight(size_t begin, size_t end) const {
  const float m = min_.RangeMin(begin, end);
  return m == MinTree::kEmpty ? std::numeric_limits<double>::infinity() : m;
}

size_t PrioritizedSelector::Sample(size_t begin, size_t end, double u) const {
  const double lo = sum_.PrefixSum(begin);
  const double mass = sum_.PrefixSum(end) - lo;
  if (!(mass > 0.0)) throw Error(ErrorCode::kInternal, "prioritized selector: empty range");
  size_t slot = sum_.Find(lo + u * mass);
  // Rounding at the range edges: clamp back onto a positive slot inside the range.
  if (slot < begin || slot >= end || sum_.Get(slot) <= 0.0) {
    slot = sum_.Find(lo + 0.5 * mass);
  }
  return slot;
}

}  // namespace apprentice::replay
