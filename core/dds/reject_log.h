// Makes a process's reject counters visible: as named values for its stats topic ("rejects" and
// "reject.<reason>" for each reason seen) and as a log line at most every 10 s while they grow.
// Without it a forged or malformed sample would be dropped without a trace but a counter.
#pragma once

#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/dds/validation.h"

namespace apprentice::dds {

// ("rejects", total) then ("reject.<reason>", count) for every reason with a count.
inline std::vector<std::pair<std::string, double>> RejectValues(const RejectCounters& counters) {
  std::vector<std::pair<std::string, double>> out{
      {"rejects", static_cast<double>(counters.Total())}};
  for (const auto& [name, count] : counters.Snapshot())
    if (count > 0) out.emplace_back("reject." + name, static_cast<double>(count));
  return out;
}

// Not thread-safe: one caller (e.g. the stats loop).
class RejectLog {
 public:
  explicit RejectLog(std::string what, std::chrono::seconds period = std::chrono::seconds(10))
      : what_(std::move(what)), period_(period) {}

  // Logs the counts that grew since the last line, if the period has passed.
  void Maybe(const RejectCounters& counters) {
    const auto now = std::chrono::steady_clock::now();
    if (now < next_ || counters.Total() == logged_total_) return;
    std::string text;
    const auto snapshot = counters.Snapshot();
    if (last_.size() != snapshot.size()) last_.assign(snapshot.size(), 0);
    for (size_t i = 0; i < snapshot.size(); ++i) {
      const uint64_t grown = snapshot[i].second - last_[i];
      if (grown > 0)
        text += (text.empty() ? "" : ", ") + snapshot[i].first + " " + std::to_string(grown);
      last_[i] = snapshot[i].second;
    }
    logged_total_ = counters.Total();
    next_ = now + period_;
    spdlog::warn("rejected {} ({}; {} in all)", what_, text, logged_total_);
  }

 private:
  std::string what_;
  std::chrono::seconds period_;
  std::chrono::steady_clock::time_point next_{};
  uint64_t logged_total_ = 0;
  std::vector<uint64_t> last_;
};

}  // namespace apprentice::dds
