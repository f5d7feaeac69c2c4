// Rates for the stats topics: events per second over the interval since the last reading.
#pragma once

#include <chrono>
#include <cstdint>

namespace apprentice::runtime {

class RateMeter {
 public:
  using Clock = std::chrono::steady_clock;
  RateMeter() : last_time_(Clock::now()) {}
  // total: the running count (monotone). Returns events/s since the previous call.
  double Rate(uint64_t total) {
    const auto now = Clock::now();
    const double dt = std::chrono::duration<double>(now - last_time_).count();
    const double rate = dt > 0 ? static_cast<double>(total - last_total_) / dt : 0.0;
    last_time_ = now;
    last_total_ = total;
    return rate;
  }

 private:
  Clock::time_point last_time_;
  uint64_t last_total_ = 0;
};

// True once per period; for "publish stats every second" loops.
class Ticker {
 public:
  using Clock = std::chrono::steady_clock;
  explicit Ticker(std::chrono::milliseconds period) : period_(period), next_(Clock::now() + period) {}
  bool Due() {
    const auto now = Clock::now();
    if (now < next_) return false;
    next_ = now + period_;
    return true;
  }

 private:
  std::chrono::milliseconds period_;
  Clock::time_point next_;
};

}  // namespace apprentice::runtime
