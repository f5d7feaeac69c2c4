// Samples-per-insert rate limiter with Reverb's SampleToInsertRatio semantics, as a state object
// the table consults under its own mutex (the table does the waiting, with timeouts).
//
//   diff = inserts · samples_per_insert − samples         (inserts: agent steps, not demos)
//   an insert of k steps is admitted when size + k ≤ min_size_to_sample (stage 1: fill up),
//     or when diff + k · spi ≤ max_diff;
//   a sample of b sequences is admitted when size ≥ min_size_to_sample and diff − b ≥ min_diff.
//   With one error_buffer e: min_diff = spi · min_size − e, max_diff = spi · min_size + e.
//
// Deadlock freedom, checked at construction (Error(kInvalidArgument) otherwise): the server
// samples whole batches and inserts whole chunks, so a blocked insert (diff > max_diff − k·spi)
// and a blocked sample (diff < min_diff + b) must not both be possible for the largest chunk K
// and batch B the table admits: max_diff − min_diff ≥ K·spi + B, i.e. e ≥ (K·spi + B) / 2
// (Reverb's "≥ 2·max(1, spi)" is the K = B = 1 case); the chunk that completes stage 1 must be
// admitted before any sample is possible: e ≥ (K − 1)·spi; and min_size ≤ capacity (else the
// table never gets there).
// Samples that touch only demonstrations (min_demo_fraction 1) are not rate limited: they
// consume no collected data.
//
// Shards (shards = N > 1): the limit holds for the run, not for each shard. inserts and samples
// in diff are the run's: this table's own plus its peer shards' last reported counts
// (SetPeerCounts), and the diff range is centred on the union's fill-up, spi · N · min_size (each
// shard fills min_size_to_sample before it can be sampled). Every shard past its fill-up then
// admits and blocks on the same diff, as one server's table does, whatever its share of the
// samples (which follows priority mass); a shard whose actors stopped holds nobody back. The
// bounds checks below are the same: they involve only the width of the range. Differences from
// one table:
//   - a shard's fill-up ignores the diff, the chunk that crosses min_size_to_sample included, so
//     that no peer (a dead one that left the diff high, say) can keep a shard from filling up;
//     the run's diff can therefore pass max_diff once at the start, by up to spi · (N − 1) ·
//     min_size (the shards that fill up last), and samples bring it back;
//   - until every peer's counts have been heard once (SetPeersKnown), nothing past the fill-up
//     is admitted: after a resume the own counts alone would be far from the run's;
//   - a peer's counts arrive ~20 ms late. The views converge once counts stop changing, so the
//     deadlock argument is that of one table.
//
// Thread-safety: none; the table calls it under its mutex. Cost O(1).
#pragma once

#include <cstdint>
#include <limits>
#include <string>

namespace apprentice::replay {

struct RateLimiterOptions {
  double samples_per_insert = 0.0;  // ≤ 0: no ratio, only the minimum size (Reverb's MinSize)
  uint64_t min_size_to_sample = 1;
  double error_buffer = 0.0;  // used when samples_per_insert > 0
  // Largest insert (steps) and sample (sequences) the table will ask about.
  uint64_t max_insert_steps = 1;
  uint64_t max_sample_batch = 1;
  uint64_t capacity = std::numeric_limits<uint64_t>::max();  // agent capacity of the table
  uint32_t shards = 1;  // the run's replay shards (replay.shards)
};

class RateLimiter {
 public:
  explicit RateLimiter(const RateLimiterOptions& options);

  // size: the table's agent size (demos excluded).
  bool CanInsert(uint64_t size, uint64_t steps) const;
  bool CanSample(uint64_t size, uint64_t sequences) const;
  void Inserted(uint64_t steps) { inserts_ += steps; }
  void Sampled(uint64_t sequences) { samples_ += sequences; }
  void Deleted(uint64_t steps) { deletes_ += steps; }

  // The peer shards' counts, summed (shards > 1; replaces the previous sums).
  void SetPeerCounts(uint64_t inserts, uint64_t samples) {
    peer_inserts_ = inserts;
    peer_samples_ = samples;
  }
  // Every peer has been heard (or has had its chance to be): admissions past the fill-up start.
  void SetPeersKnown() { peers_known_ = true; }
  bool peers_known() const { return peers_known_; }
  // Run-wide: this table's counts plus its peers'.
  double diff() const {
    return static_cast<double>(inserts_ + peer_inserts_) * spi_ -
           static_cast<double>(samples_ + peer_samples_);
  }
  double min_diff() const { return min_diff_; }
  double max_diff() const { return max_diff_; }
  // This table's own counts (what a checkpoint keeps; peers report theirs again).
  uint64_t inserts() const { return inserts_; }
  uint64_t samples() const { return samples_; }
  uint64_t peer_inserts() const { return peer_inserts_; }
  uint64_t peer_samples() const { return peer_samples_; }
  uint64_t deletes() const { return deletes_; }
  const RateLimiterOptions& options() const { return options_; }
  // For checkpoint restore.
  void SetCounts(uint64_t inserts, uint64_t samples, uint64_t deletes) {
    inserts_ = inserts;
    samples_ = samples;
    deletes_ = deletes;
  }
  std::string Describe() const;

 private:
  RateLimiterOptions options_;
  double spi_;
  double min_diff_;
  double max_diff_;
  uint64_t inserts_ = 0;
  uint64_t samples_ = 0;
  uint64_t deletes_ = 0;
  uint64_t peer_inserts_ = 0;
  uint64_t peer_samples_ = 0;
  bool peers_known_ = true;  // false with shards > 1 and a ratio, until SetPeersKnown()
};

}  // namespace apprentice::replay
