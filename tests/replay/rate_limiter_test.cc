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
  rl.Sampled(2);   // diff 24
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

}  // namespace
}  // namespace apprentice::replay
