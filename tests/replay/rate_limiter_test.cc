#include "replay_server/rate_limiter.h"

#include <gtest/gtest.h>

#include "core/common/error.h"

namespace apprentice::replay {
namespace {

RateLimiterOptions Ratio(double spi, uint64_t min_size, double buffer, uint64_t k = 1,
                         uint64_t b = 1) {
  RateLimiterOptions o;
  o.samples_per_insert = spi;
  o.min_size_to_sample = min_size;
  o.error_buffer = buffer;
  o.max_insert_steps = k;
  o.max_sample_batch = b;
  o.capacity = 1000;
  return o;
}

TEST(RateLimiterTest, MinSizeStage) {
  RateLimiter rl(Ratio(0.0, 5, 0.0));  // MinSize only
  EXPECT_FALSE(rl.CanSample(4, 1));
  EXPECT_TRUE(rl.CanSample(5, 1000000));
  EXPECT_TRUE(rl.CanInsert(5, 1000000));
}

TEST(RateLimiterTest, SampleToInsertRatioSemantics) {
  // spi 2, min size 10, buffer 6: diff range [14, 26].
  RateLimiter rl(Ratio(2.0, 10, 6.0));
  EXPECT_DOUBLE_EQ(rl.min_diff(), 14.0);
  EXPECT_DOUBLE_EQ(rl.max_diff(), 26.0);
  for (int i = 0; i < 10; ++i) {
    ASSERT_TRUE(rl.CanInsert(i, 1));  // stage 1: always
    EXPECT_FALSE(rl.CanSample(i, 1));
    rl.Inserted(1);
  }
  // diff = 20. Sampling allowed down to 14: 6 samples.
  EXPECT_TRUE(rl.CanSample(10, 6));
  EXPECT_FALSE(rl.CanSample(10, 7));
  // Inserts allowed up to diff 26: 3 more steps.
  EXPECT_TRUE(rl.CanInsert(10, 3));
  EXPECT_FALSE(rl.CanInsert(10, 4));
  rl.Inserted(3);  // diff 26
  EXPECT_FALSE(rl.CanInsert(13, 1));
  rl.Sampled(2);  // diff 24
  EXPECT_TRUE(rl.CanInsert(13, 1));
  rl.Sampled(10);  // diff 14
  EXPECT_FALSE(rl.CanSample(13, 1));
  EXPECT_TRUE(rl.CanInsert(13, 1));
}

TEST(RateLimiterTest, RejectsBoundsThatCouldDeadlock) {
  // Reverb's rule: buffer must cover one insert and one sample.
  EXPECT_THROW(RateLimiter(Ratio(4.0, 10, 2.0)), Error);
  // Batches of 256 and chunks of 50 at spi 8: need buffer ≥ (400 + 256) / 2 = 328 and
  // ≥ 49·8 = 392 for the chunk that completes the minimum size.
  EXPECT_THROW(RateLimiter(Ratio(8.0, 1000, 300.0, 50, 256)), Error);
  EXPECT_THROW(RateLimiter(Ratio(8.0, 1000, 350.0, 50, 256)), Error);
  EXPECT_NO_THROW(RateLimiter(Ratio(8.0, 1000, 392.0, 50, 256)));
  // min size beyond capacity: sampling could never start.
  RateLimiterOptions o = Ratio(1.0, 2000, 10.0);
  EXPECT_THROW(RateLimiter{o}, Error);
  EXPECT_THROW(RateLimiter(Ratio(1.0, 0, 10.0)), Error);
  try {
    RateLimiter(Ratio(8.0, 1000, 300.0, 50, 256));
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kInvalidArgument);
    EXPECT_NE(std::string(e.what()).find("error_buffer"), std::string::npos) << e.what();
  }
}

// With the accepted bounds, from any reachable state either a largest insert or a largest
// sample is admitted: walk a long random schedule and check it never gets stuck.
TEST(RateLimiterTest, AcceptedBoundsNeverDeadlock) {
  RateLimiter rl(Ratio(8.0, 1000, 392.0, 50, 256));
  uint64_t size = 0;
  uint64_t seed = 1;
  for (int step = 0; step < 200000; ++step) {
    seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
    const uint64_t k = 1 + (seed >> 33) % 50;
    const uint64_t b = 1 + (seed >> 40) % 256;
    const bool ins = rl.CanInsert(size, 50) || rl.CanInsert(size, k);
    const bool smp = rl.CanSample(size, 256) || rl.CanSample(size, b);
    ASSERT_TRUE(rl.CanInsert(size, 50) || rl.CanSample(size, 256)) << "stuck at step " << step;
    if (ins && ((seed >> 20) & 1 || !smp)) {
      const uint64_t n = rl.CanInsert(size, k) ? k : 50;
      rl.Inserted(n);
      size = std::min<uint64_t>(size + n, 1000);
    } else if (smp) {
      rl.Sampled(rl.CanSample(size, b) ? b : 256);
    }
  }
}

// Two shards, each limiter told the other's counts after every step (the exchange without its
// delay: shard_fairness_test.cc has the delay), and the learner drawing 90 % of its samples from
// shard 0 (its priority mass is larger).
// Run-wide, both shards' actors insert at the same pace and the run's ratio holds; limited each
// on its own (shards 1), shard 1's inserts follow its 10 % of the samples.
struct TwoShards {
  RateLimiter a, b;
  uint64_t size_a = 0, size_b = 0;
  explicit TwoShards(uint32_t shards) : a(Options(shards)), b(Options(shards)) {
    a.SetPeersKnown();
    b.SetPeersKnown();
  }
  static RateLimiterOptions Options(uint32_t shards) {
    RateLimiterOptions o = Ratio(2.0, 10, 40.0, 4, 8);
    o.shards = shards;
    return o;
  }
  void Exchange(bool run_wide) {
    if (!run_wide) return;
    a.SetPeerCounts(b.inserts(), b.samples());
    b.SetPeerCounts(a.inserts(), a.samples());
  }
  // One round: each shard's actor offers a chunk of 4, then the learner asks for a batch of 8
  // from shard 0 nine times in ten.
  void Round(int round, bool run_wide, bool b_alive = true) {
    // Who offers first alternates, as the waiting chunks of one server race for the room.
    for (int i = 0; i < 2; ++i) {
      if ((round + i) % 2 == 0 && a.CanInsert(size_a, 4)) a.Inserted(4), size_a += 4;
      if ((round + i) % 2 == 1 && b_alive && b.CanInsert(size_b, 4)) b.Inserted(4), size_b += 4;
      Exchange(run_wide);
    }
    RateLimiter& from = (round % 10 != 0 || !b_alive) ? a : b;
    const uint64_t size = &from == &a ? size_a : size_b;
    if (from.CanSample(size, 8)) from.Sampled(8);
    Exchange(run_wide);
  }
};

TEST(RateLimiterTest, ShardsCentreTheRangeOnTheUnionsFillUp) {
  RateLimiterOptions o = Ratio(2.0, 10, 6.0);
  o.shards = 2;
  RateLimiter rl(o);
  EXPECT_DOUBLE_EQ(rl.min_diff(), 34.0);  // 2 · 2 · 10 ∓ 6
  EXPECT_DOUBLE_EQ(rl.max_diff(), 46.0);
  rl.Inserted(10);
  rl.SetPeerCounts(10, 0);
  EXPECT_FALSE(rl.CanSample(10, 1)) << "the peer has not been heard";
  EXPECT_FALSE(rl.CanInsert(10, 1)) << "past the fill-up before the peer was heard";
  rl.SetPeersKnown();
  rl.SetPeerCounts(0, 0);
  EXPECT_FALSE(rl.CanSample(10, 1)) << "the other shard has not filled yet";
  rl.SetPeerCounts(10, 0);
  EXPECT_TRUE(rl.CanSample(10, 6));
  EXPECT_FALSE(rl.CanSample(10, 7));
  rl.SetPeerCounts(10, 6);  // the peer served those 6
  EXPECT_FALSE(rl.CanSample(10, 1));
  EXPECT_TRUE(rl.CanInsert(10, 6));
  EXPECT_FALSE(rl.CanInsert(10, 7));
  EXPECT_EQ(rl.inserts(), 10u);  // own counts stay own (checkpoints)
  EXPECT_EQ(rl.peer_inserts(), 10u);
}

TEST(RateLimiterTest, RunWideLimitGivesShardsEqualInsertsWhateverTheirShareOfSamples) {
  TwoShards run_wide(2), per_shard(1);
  for (int r = 0; r < 20000; ++r) {
    run_wide.Round(r, true);
    per_shard.Round(r, false);
  }
  const double a = run_wide.a.inserts(), b = run_wide.b.inserts();
  EXPECT_GT(a + b, 20000.0) << "the run stalled";
  EXPECT_NEAR(b / (a + b), 0.5, 0.01) << a << " vs " << b;
  // The run's samples per insert: 2, within the error buffer.
  const double diff =
      2.0 * (a + b) - static_cast<double>(run_wide.a.samples() + run_wide.b.samples());
  EXPECT_GE(diff, run_wide.a.min_diff() - 8);
  EXPECT_LE(diff, run_wide.a.max_diff());
  // Each shard on its own: shard 1 gets about its 10 % of the samples' worth of inserts.
  const double pa = per_shard.a.inserts(), pb = per_shard.b.inserts();
  EXPECT_LT(pb / (pa + pb), 0.2) << pa << " vs " << pb;
}

// A peer that left the run's diff at its maximum (and died, say) cannot keep a shard from filling
// up: the chunk that crosses min_size_to_sample is admitted whatever the diff.
TEST(RateLimiterTest, AShardFillsUpWhateverItsPeersLeftInTheDiff) {
  RateLimiterOptions o = Ratio(2.0, 10, 6.0, 4, 1);
  o.shards = 2;
  RateLimiter rl(o);
  rl.SetPeersKnown();
  rl.SetPeerCounts(23, 0);  // diff 46 = max_diff
  EXPECT_TRUE(rl.CanInsert(0, 4));
  rl.Inserted(8);
  EXPECT_TRUE(rl.CanInsert(8, 4)) << "the chunk that completes the fill-up";
  rl.Inserted(4);
  EXPECT_FALSE(rl.CanInsert(12, 1));
  EXPECT_TRUE(rl.CanSample(12, 1));
}

TEST(RateLimiterTest, RunWideLimitGoesOnWhenOneShardsActorsStop) {
  TwoShards t(2);
  for (int r = 0; r < 200; ++r) t.Round(r, true);  // both fill up
  ASSERT_GE(t.size_b, 10u);
  const uint64_t a_before = t.a.inserts(), samples_before = t.a.samples();
  for (int r = 0; r < 10000; ++r) t.Round(r, true, /*b_alive=*/false);
  EXPECT_GT(t.a.inserts() - a_before, 8000u) << "shard 0's actors were held back";
  EXPECT_GT(t.a.samples() - samples_before, 16000u) << "sampling stalled";
}

// Run-wide with stale views (each shard hears the other's counts only every few steps): from
// any state with the views brought up to date, a largest insert or a largest sample is
// admitted somewhere.
TEST(RateLimiterTest, RunWideBoundsNeverDeadlockOnceViewsAgree) {
  RateLimiterOptions o = Ratio(8.0, 1000, 392.0, 50, 256);
  o.shards = 2;
  RateLimiter s[2] = {RateLimiter(o), RateLimiter(o)};
  s[0].SetPeersKnown();
  s[1].SetPeersKnown();
  uint64_t size[2] = {0, 0};
  uint64_t seed = 7;
  for (int step = 0; step < 200000; ++step) {
    seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
    const int k = (seed >> 62) & 1;
    const uint64_t n = 1 + (seed >> 33) % 50, b = 1 + (seed >> 40) % 256;
    if (step % 7 == 0) {
      s[0].SetPeerCounts(s[1].inserts(), s[1].samples());
      s[1].SetPeerCounts(s[0].inserts(), s[0].samples());
      bool any = false;
      for (int j = 0; j < 2; ++j)
        any |= s[j].CanInsert(size[j], 50) || s[j].CanSample(size[j], 256);
      ASSERT_TRUE(any) << "stuck at step " << step;
    }
    if ((seed >> 20) & 1) {
      if (s[k].CanInsert(size[k], n))
        s[k].Inserted(n), size[k] = std::min<uint64_t>(size[k] + n, 1000);
    } else if (s[k].CanSample(size[k], b)) {
      s[k].Sampled(b);
    }
  }
  EXPECT_GT(s[0].samples() + s[1].samples(), 1000u);
}

}  // namespace
}  // namespace apprentice::replay
