#include "replay_server/rate_limiter.h"

#include <cmath>

#include "core/common/error.h"

namespace apprentice::replay {
namespace {

[[noreturn]] void Impossible(const std::string& why) {
  throw Error(ErrorCode::kInvalidArgument, "rate limiter: " + why);
}

}  // namespace

RateLimiter::RateLimiter(const RateLimiterOptions& o) : options_(o) {
  if (o.min_size_to_sample < 1) Impossible("min_size_to_sample must be >= 1");
  if (o.min_size_to_sample > o.capacity) {
    Impossible("min_size_to_sample " + std::to_string(o.min_size_to_sample) +
               " exceeds the table capacity " + std::to_string(o.capacity) +
               ": sampling could never start");
  }
  if (o.shards < 1) Impossible("shards must be >= 1");
  if (o.max_insert_steps < 1 || o.max_sample_batch < 1) {
    Impossible("max_insert_steps and max_sample_batch must be >= 1");
  }
  if (!(o.samples_per_insert > 0.0)) {
    // MinSize limiter: the ratio never blocks, and peers' counts do not matter.
    spi_ = 1.0;
    min_diff_ = -std::numeric_limits<double>::infinity();
    max_diff_ = std::numeric_limits<double>::infinity();
    return;
  }
  if (!std::isfinite(o.samples_per_insert) || !std::isfinite(o.error_buffer) ||
      o.error_buffer < 0.0) {
    Impossible("samples_per_insert and error_buffer must be finite, error_buffer >= 0");
  }
  spi_ = o.samples_per_insert;
  peers_known_ = o.shards <= 1;
  const double offset = spi_ * static_cast<double>(o.min_size_to_sample) * o.shards;
  min_diff_ = offset - o.error_buffer;
  max_diff_ = offset + o.error_buffer;
  const double needed =
      static_cast<double>(o.max_insert_steps) * spi_ + static_cast<double>(o.max_sample_batch);
  if (max_diff_ - min_diff_ < needed) {
    Impossible("error_buffer " + std::to_string(o.error_buffer) + " is too small for chunks of " +
               std::to_string(o.max_insert_steps) + " steps at samples_per_insert " +
               std::to_string(spi_) + " and batches of " + std::to_string(o.max_sample_batch) +
               ": inserts and samples could both block forever; need error_buffer >= " +
               std::to_string(needed / 2));
  }
  // Stage 1 ends with a chunk that crosses min_size_to_sample; it must be admitted although
  // nothing can be sampled yet: spi · (min_size + K − 1) ≤ max_diff (with N shards, the last
  // shard to fill: spi · (N · min_size + K − 1)).
  const double crossing = spi_ * (static_cast<double>(o.min_size_to_sample) * o.shards +
                                  static_cast<double>(o.max_insert_steps - 1));
  if (crossing > max_diff_) {
    Impossible("error_buffer " + std::to_string(o.error_buffer) +
               " is too small: the chunk that completes min_size_to_sample (up to " +
               std::to_string(o.max_insert_steps) +
               " steps) would be blocked before any sample "
               "is allowed; need error_buffer >= " +
               std::to_string(spi_ * static_cast<double>(o.max_insert_steps - 1)));
  }
}

bool RateLimiter::CanInsert(uint64_t size, uint64_t steps) const {
  if (size + steps <= options_.min_size_to_sample) return true;
  if (options_.shards > 1 && size < options_.min_size_to_sample) return true;  // fill-up ends
  if (!peers_known_) return false;
  return diff() + static_cast<double>(steps) * spi_ <= max_diff_;
}

bool RateLimiter::CanSample(uint64_t size, uint64_t sequences) const {
  if (size < options_.min_size_to_sample || !peers_known_) return false;
  return diff() - static_cast<double>(sequences) >= min_diff_;
}

std::string RateLimiter::Describe() const {
  if (!(options_.samples_per_insert > 0.0)) {
    return "min size " + std::to_string(options_.min_size_to_sample);
  }
  std::string s = "samples_per_insert " + std::to_string(spi_) + ", min size " +
                  std::to_string(options_.min_size_to_sample) + ", diff range [" +
                  std::to_string(min_diff_) + ", " + std::to_string(max_diff_) + "], diff " +
                  std::to_string(diff());
  if (options_.shards > 1) {
    s += " (run-wide over " + std::to_string(options_.shards) + " shards" +
         (peers_known_ ? ")" : ", waiting to hear every peer)");
  }
  return s;
}

}  // namespace apprentice::replay
