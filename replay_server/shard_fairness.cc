#include "replay_server/shard_fairness.h"

#include <cmath>
#include <string>

#include "core/common/error.h"

namespace apprentice::replay {

ShardFairness::ShardFairness(ShardFairnessOptions options)
    : options_(options), tracks_(options.shards > 0 ? options.shards : 0) {
  if (options_.shards < 1 || options_.shard < 0 || options_.shard >= options_.shards ||
      !(options_.tau_s > 0.0) || !(options_.fresh_s > 0.0) ||
      !(options_.tolerance >= 0.0 && options_.tolerance < 1.0)) {
    throw Error(ErrorCode::kInvalidArgument, "shard fairness: shard " +
                                                 std::to_string(options_.shard) + " of " +
                                                 std::to_string(options_.shards) +
                                                 ", tau_s and fresh_s > 0, tolerance in [0, 1)");
  }
}

void ShardFairness::Heard(int shard, double t, uint64_t inserts, bool waiting) {
  if (shard < 0 || shard >= options_.shards) return;
  Track& k = tracks_[shard];
  if (k.heard && t > k.last_t && inserts >= k.inserts) {
    const double dt = t - k.last_t;
    const double instant = static_cast<double>(inserts - k.inserts) / dt;
    k.rate += (1.0 - std::exp(-dt / options_.tau_s)) * (instant - k.rate);
  } else if (k.heard && inserts < k.inserts) {
    k.rate = 0.0;  // a restart without its counts: start over
  }
  if (!k.heard || t >= k.last_t) {
    k.heard = true;
    k.last_t = t;
    k.inserts = inserts;
    k.waiting = waiting;
  }
}

bool ShardFairness::Defer(double t) {
  const double own = tracks_[options_.shard].rate;
  bool slower_peer_waits = false;
  for (int j = 0; j < options_.shards; ++j) {
    if (j == options_.shard) continue;
    const Track& p = tracks_[j];
    if (p.heard && p.waiting && t - p.last_t <= options_.fresh_s &&
        p.rate < (1.0 - options_.tolerance) * own)
      slower_peer_waits = true;
  }
  if (!slower_peer_waits || t < resume_until_) {
    deferring_since_ = -1.0;
    return false;
  }
  if (deferring_since_ < 0.0) deferring_since_ = t;
  if (t - deferring_since_ > options_.tau_s) {  // the cap: let this shard insert for a while
    deferring_since_ = -1.0;
    resume_until_ = t + options_.fresh_s;
    return false;
  }
  return true;
}

}  // namespace apprentice::replay
