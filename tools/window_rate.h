// The rate of a counter that never decreases, over a sliding window of readings: what the
// monitor shows as env steps/s. A per-interval rate of a rate-limited run jumps between 0 (the
// actors wait for the learner) and several hundred; the window's rate is the steady figure.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <utility>

namespace apprentice::tools {

class WindowRate {
 public:
  explicit WindowRate(double window_s = 10.0) : window_s_(window_s) {}

  // A reading of the counter at time t (seconds, non-decreasing). Returns the rate over the
  // readings of the last window_s seconds (the oldest one kept is at most window_s old), or a
  // negative value while they span less than min_span_s (too little to say).
  double Add(double t, uint64_t count, double min_span_s = 1.0) {
    readings_.emplace_back(t, count);
    while (readings_.size() > 2 &&
           (t - readings_.front().first > window_s_ || readings_.size() > kMaxReadings))
      readings_.pop_front();
    const auto& [t0, c0] = readings_.front();
    const double span = t - t0;
    if (span < min_span_s || count < c0) return -1.0;
    return static_cast<double>(count - c0) / span;
  }

 private:
  static constexpr size_t kMaxReadings = 10000;  // readings faster than expected stay bounded
  double window_s_;
  std::deque<std::pair<double, uint64_t>> readings_;
};

}  // namespace apprentice::tools
