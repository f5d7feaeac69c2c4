#include "replay_server/shard_fairness.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "core/common/error.h"
#include "replay_server/rate_limiter.h"

namespace apprentice::replay {
namespace {

TEST(ShardFairnessTest, DefersOnlyToAFreshWaitingSlowerPeer) {
  ShardFairness f({.shard = 0, .shards = 3, .tau_s = 1.0, .fresh_s = 0.25, .tolerance = 0.1});
  // Shard 0 inserts 100 steps/s, shard 1 10/s, shard 2 nothing; 1 s of 20 ms reports.
  for (int i = 0; i <= 50; ++i) {
    const double t = 0.02 * i;
    f.Heard(0, t, 2 * i, true);
    f.Heard(1, t, i / 5, /*waiting=*/false);
    f.Heard(2, t, 0, /*waiting=*/false);
  }
  EXPECT_NEAR(f.rate(0), 100.0 * (1 - std::exp(-1.0)), 5.0);
  EXPECT_FALSE(f.Defer(1.0)) << "slower peers that do not wait hold nobody back";
  f.Heard(1, 1.02, 10, /*waiting=*/true);
  EXPECT_TRUE(f.Defer(1.02)) << "a slower peer with waiting inserts goes first";
  EXPECT_FALSE(f.Defer(1.02 + 0.3)) << "a peer not heard from for fresh_s (dead) holds nobody back";
  // Rates equal within the tolerance: nobody defers.
  ShardFairness g({.shard = 0, .shards = 2, .tau_s = 1.0, .fresh_s = 0.25, .tolerance = 0.1});
  for (int i = 0; i <= 100; ++i) {
    g.Heard(0, 0.02 * i, 20 * i, true);
    g.Heard(1, 0.02 * i, 19 * i, true);
  }
  EXPECT_FALSE(g.Defer(2.0));
}

TEST(ShardFairnessTest, RecentRatesNotHistory) {
  // Shard 1 was idle for 10 s, then inserts as fast as shard 0: after a few time constants it no
  // longer takes precedence to catch up on the steps it never offered.
  ShardFairness f({.shard = 0, .shards = 2, .tau_s = 1.0, .fresh_s = 0.25, .tolerance = 0.1});
  uint64_t a = 0, b = 0;
  for (int i = 0; i <= 1000; ++i) {
    const double t = 0.02 * i;
    a += 2;
    if (t > 10.0) b += 2;
    f.Heard(0, t, a, true);
    f.Heard(1, t, b, true);
  }
  EXPECT_FALSE(f.Defer(20.0)) << f.rate(0) << " vs " << f.rate(1);
}

TEST(ShardFairnessTest, HoldsBackAtMostTauAtATime) {
  // A peer that waits and never inserts (one that cannot hear this shard, say): this shard holds
  // back for tau_s, then inserts for fresh_s, and so on.
  ShardFairness f({.shard = 0, .shards = 2, .tau_s = 1.0, .fresh_s = 0.25, .tolerance = 0.1});
  int held = 0, calls = 0;
  for (int i = 0; i <= 500; ++i) {
    const double t = 0.02 * i;
    f.Heard(0, t, 10 * i, true);
    f.Heard(1, t, 0, true);
    if (t < 2.0) continue;  // rates settle
    ++calls;
    held += f.Defer(t) ? 1 : 0;
  }
  EXPECT_GT(held, 0.7 * calls);
  EXPECT_LT(held, 0.9 * calls) << "never let go of the hold";
}

TEST(ShardFairnessTest, RejectsBadOptions) {
  EXPECT_THROW(ShardFairness({.shard = 2, .shards = 2}), Error);
  EXPECT_THROW(ShardFairness({.shard = 0, .shards = 2, .tau_s = 0.0}), Error);
  EXPECT_THROW(ShardFairness({.shard = 0, .shards = 2, .tolerance = 1.0}), Error);
}

// Two shards on the run-wide limiter with an error buffer of 2.5 exchange periods of sampling, the
// learner drawing 9 of 10 batches from shard 0, and each shard hearing the other's counts only
// every 20 ms, 5 ms after they were sent (1 ms rounds). Each shard's actor always has a chunk to
// offer; who offers first in a round is random. Without the fairness rule shard 0 sees room first
// and takes most inserts; with it the shares are about equal.
struct Simulation {
  explicit Simulation(bool fair, uint64_t seed) : fair(fair), rng(seed) {
    RateLimiterOptions o;
    o.samples_per_insert = 2.0;
    o.min_size_to_sample = 40;
    o.error_buffer = 400.0;
    o.max_insert_steps = 4;
    o.max_sample_batch = 8;
    o.capacity = 100000;
    o.shards = 2;
    for (int k = 0; k < 2; ++k) {
      limiter.emplace_back(o);
      limiter.back().SetPeersKnown();
      fairness.emplace_back(ShardFairnessOptions{.shard = k, .shards = 2});
    }
  }
  void Run(int rounds) {
    for (int r = 0; r < rounds; ++r) {
      const double t = 1e-3 * r;
      const int first = std::uniform_int_distribution<int>(0, 1)(rng);
      for (int i = 0; i < 2; ++i) {
        const int k = (first + i) % 2;
        const bool past_fill = size[k] + 4 > 40;
        waiting[k] = (defer[k] && past_fill) || !limiter[k].CanInsert(size[k], 4);
        if (!waiting[k]) limiter[k].Inserted(4), size[k] += 4;
      }
      const int from = std::uniform_int_distribution<int>(0, 9)(rng) == 0 ? 1 : 0;
      if (limiter[from].CanSample(size[from], 8)) limiter[from].Sampled(8);
      // Every 20 rounds each shard publishes; the peer reads it 5 rounds later (delivery), while
      // a shard's own counts are fresh.
      if (r % 20 == 0) {
        for (int k = 0; k < 2; ++k) {
          sent[k] = {limiter[k].inserts(), limiter[k].samples(), waiting[k]};
          fairness[k].Heard(k, t, limiter[k].inserts(), waiting[k]);
          defer[k] = fair && fairness[k].Defer(t);
        }
      }
      if (r % 20 == 5) {
        for (int k = 0; k < 2; ++k) {
          const Sent& peer = sent[1 - k];
          limiter[k].SetPeerCounts(peer.inserts, peer.samples);
          fairness[k].Heard(1 - k, t, peer.inserts, peer.waiting);
          defer[k] = fair && fairness[k].Defer(t);
        }
      }
    }
  }
  double share_of_1() const {
    const double a = static_cast<double>(limiter[0].inserts());
    const double b = static_cast<double>(limiter[1].inserts());
    return b / (a + b);
  }
  bool fair;
  std::mt19937_64 rng;
  std::vector<RateLimiter> limiter;
  std::vector<ShardFairness> fairness;
  uint64_t size[2] = {0, 0};
  bool waiting[2] = {false, false};
  bool defer[2] = {false, false};
  struct Sent {
    uint64_t inserts = 0, samples = 0;
    bool waiting = false;
  } sent[2];
};

TEST(ShardFairnessTest, EqualSharesOnTheRunWideLimiterWithStaleViews) {
  Simulation unfair(false, 1), fair(true, 1);
  unfair.Run(60000);
  fair.Run(60000);
  const uint64_t run_steps = fair.limiter[0].inserts() + fair.limiter[1].inserts();
  const uint64_t unfair_steps = unfair.limiter[0].inserts() + unfair.limiter[1].inserts();
  std::printf("shard 1's share: %.3f without the rule, %.3f with it; steps %llu and %llu\n",
              unfair.share_of_1(), fair.share_of_1(), static_cast<unsigned long long>(unfair_steps),
              static_cast<unsigned long long>(run_steps));
  EXPECT_GT(run_steps, 0.9 * unfair_steps) << "fairness slowed the run";
  EXPECT_LT(unfair.share_of_1(), 0.3) << "the stale views were expected to favour shard 0";
  EXPECT_NEAR(fair.share_of_1(), 0.5, 0.06);
  // The run's ratio holds: spi · inserts − samples stays within the range (plus one round of
  // stale admissions per shard).
  const RateLimiter& l = fair.limiter[0];
  const double diff = 2.0 * static_cast<double>(run_steps) -
                      static_cast<double>(fair.limiter[0].samples() + fair.limiter[1].samples());
  EXPECT_GE(diff, l.min_diff() - 8.0 * 20);
  EXPECT_LE(diff, l.max_diff() + 8.0 * 20);
}

}  // namespace
}  // namespace apprentice::replay
