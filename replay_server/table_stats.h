// Counters of a table, read with Table::Stats() (a consistent copy taken under the lock).
// Rates are not kept here: RateWindow turns two successive readings into per-second figures.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <string>

#include "core/replay/chunk_validation.h"

namespace apprentice::replay {

struct TableStats {
  std::string name;
  uint64_t size = 0;  // live steps, demos included
  uint64_t demo_count = 0;
  uint64_t capacity = 0;       // agent capacity
  uint64_t total_inserts = 0;  // agent steps ever inserted
  uint64_t chunks_inserted = 0;
  uint64_t chunks_linked = 0;  // chunks that continued their stream's previous chunk
  uint64_t evicted = 0;        // agent steps evicted (FIFO)
  uint64_t stale_dropped = 0;  // always 0: kept for the checkpoint and stats layout
  uint64_t total_samples = 0;  // sequences served
  uint64_t batches = 0;
  uint64_t not_ready = 0;  // sample calls that timed out
  uint64_t bad_requests = 0;
  uint64_t rate_limiter_waits = 0;        // insert or sample calls that had to wait
  double rate_limiter_wait_s = 0.0;       // total time spent waiting
  uint64_t priority_updates = 0;          // keys whose priority was applied
  uint64_t evicted_key_updates = 0;       // updates for keys no longer held (ignored)
  uint64_t invalid_priority_updates = 0;  // unknown keys; non-finite, negative or > max_priority
  // Step accounting: every agent step an actor had acknowledged is inserted, rejected or lost.
  uint64_t rejected_steps = 0;     // steps of rejected training chunks (rate-limit retries aside)
  uint64_t lost_to_restarts = 0;   // steps taken in after the last checkpoint of a server that died
  double weight_mean = 0.0;        // mean selection weight p^α over live items
  double demo_weight_sum = 0.0;    // Σ p^α over the demonstrations
  double priority_max = 0.0;       // largest raw priority seen (new items get it)
  double beta = 1.0;               // β of the next batch
  double rate_limiter_diff = 0.0;  // run-wide with shards (rate_limiter.h)
  uint64_t limiter_inserts = 0, limiter_samples = 0;  // the rate limiter's own counts ...
  uint64_t peer_inserts = 0, peer_samples = 0;        // ... and its peer shards' (shards > 1)
  std::array<uint64_t, kNumRejectReasons> rejects{};
  uint64_t total_rejects() const {
    uint64_t n = 0;
    for (uint64_t r : rejects) n += r;
    return n;
  }
};

// Per-second rates from successive stats readings. Not thread-safe; one per publisher.
class RateWindow {
 public:
  struct Rates {
    double inserts_per_s = 0.0;
    double samples_per_s = 0.0;
  };
  Rates Update(const TableStats& stats, std::chrono::steady_clock::time_point now) {
    Rates r;
    if (has_previous_) {
      const double dt = std::chrono::duration<double>(now - last_time_).count();
      if (dt > 0) {
        r.inserts_per_s = static_cast<double>(stats.total_inserts - last_inserts_) / dt;
        r.samples_per_s = static_cast<double>(stats.total_samples - last_samples_) / dt;
      }
    }
    has_previous_ = true;
    last_time_ = now;
    last_inserts_ = stats.total_inserts;
    last_samples_ = stats.total_samples;
    return r;
  }

 private:
  bool has_previous_ = false;
  std::chrono::steady_clock::time_point last_time_;
  uint64_t last_inserts_ = 0;
  uint64_t last_samples_ = 0;
};

}  // namespace apprentice::replay
