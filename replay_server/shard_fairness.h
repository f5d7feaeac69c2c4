// Which shard goes first when the actors of several replay shards wait on the run-wide rate
// limiter (rate_limiter.h, "Shards").
//
// Why it is needed: every shard admits inserts on the same run-wide diff, but each sees its own
// samples at once and its peers' ~20 ms later. The shard that serves most of the samples (the
// one with the most priority mass, e.g. shard 0 with the demonstrations) therefore sees room
// first every time, and when the room fits about one chunk (a tight error_buffer) it would take
// every insert. One server is fair by chance instead: its waiting chunks race for the room.
//
// The rule: a shard holds its inserts back while a peer it heard from within fresh_s has inserts
// waiting and a recent insert rate below (1 − tolerance) of its own. Recent rates are
// exponential moving averages (time constant tau_s) of the insert counts the shards publish, so
// shards that all wait insert at the same pace, and history does not count: a shard whose actors
// were slow and did not wait does not take everything later to catch up. A shard without waiting
// inserts (slow actors, or none) and a silent one (dead) hold nobody back. The slowest waiting
// shard defers to nobody and is held only by the diff, so the limiter's deadlock freedom stands
// once the shards' views agree; in case they never do (a peer that cannot hear this one, say),
// a shard holds back for at most tau_s at a time, then not for fresh_s.
//
// It equalises shards, not actors: with actors spread unevenly (3 on 2 shards), a waiting shard's
// actors share its half of the inserts.
//
// Times are seconds on one steady clock. Not thread-safe (the limiter thread owns it).
#pragma once

#include <cstdint>
#include <vector>

namespace apprentice::replay {

struct ShardFairnessOptions {
  int shard = 0;
  int shards = 1;
  double tau_s = 2.0;
  double fresh_s = 0.25;
  double tolerance = 0.1;
};

class ShardFairness {
 public:
  explicit ShardFairness(ShardFairnessOptions options);

  // A shard's counts at time t: its agent steps admitted so far and whether inserts were waiting
  // on its rate limiter (`shard` may be this one).
  void Heard(int shard, double t, uint64_t inserts, bool waiting);
  // Whether this shard should hold its inserts back at time t (calls come in time order).
  bool Defer(double t);
  // The recent insert rate (steps/s) of a shard (0 until heard twice).
  double rate(int shard) const { return tracks_[shard].rate; }

 private:
  struct Track {
    bool heard = false;
    double last_t = 0.0;
    uint64_t inserts = 0;
    double rate = 0.0;
    bool waiting = false;
  };
  ShardFairnessOptions options_;
  std::vector<Track> tracks_;
  double deferring_since_ = -1.0;  // start of the current hold (< 0: none)
  double resume_until_ = -1.0;     // after a capped hold: no hold before this time
};

}  // namespace apprentice::replay
