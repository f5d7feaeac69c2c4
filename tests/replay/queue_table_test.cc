#include "replay_server/queue_table.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <future>
#include <thread>

#include "tests/replay/test_util.h"

namespace apprentice::replay {
namespace {

using namespace std::chrono_literals;
using testing::MakeChunk;

QueueOptions Options(size_t capacity = 100) {
  QueueOptions o;
  o.obs_dim = 2;
  o.act_dim = 1;
  o.capacity = capacity;
  o.max_chunk_steps = static_cast<uint32_t>(std::min<size_t>(20, capacity));
  return o;
}

SampleSpec Spec(uint32_t batch, uint32_t seq_len, std::chrono::milliseconds timeout = 100ms) {
  SampleSpec s;
  s.batch_size = batch;
  s.sequence_length = seq_len;
  s.timeout = timeout;
  return s;
}

TEST(QueueTableTest, ServesEachStepOnceInOrderSplitAtEpisodeAndChunkEnds) {
  QueueTable q(Options());
  auto a = MakeChunk(2, 1, 6, 0, true, {{2, step_flags::kTerminated}});
  a.log_probs = {-0.1f, -0.2f, -0.3f, -0.4f, -0.5f, -0.6f};
  auto b = MakeChunk(2, 1, 3, 6, false);
  ASSERT_EQ(q.Insert(a.view()).status, Status::kOk);
  ASSERT_EQ(q.Insert(b.view()).status, Status::kOk);
  SampleBatch batch;
  ASSERT_EQ(q.Sample(Spec(10, 5), 0, 0, &batch), Status::kOk);  // up to 4 steps a sequence
  ASSERT_EQ(batch.batch_size, 3u);
  EXPECT_EQ(batch.lengths, (std::vector<uint32_t>{3, 3, 3}));  // 0-2 | 3-5 | 6-8
  EXPECT_EQ(batch.keys, (std::vector<uint64_t>{0, 3, 6}));
  EXPECT_EQ(batch.step_flags[0 * 4 + 2], step_flags::kTerminated);
  EXPECT_EQ(batch.step_flags[1 * 4 + 2], 0);  // chunk end: bootstrap
  EXPECT_FLOAT_EQ(batch.behaviour_log_probs[1 * 4 + 0], -0.4f);
  EXPECT_FLOAT_EQ(batch.observations[(1 * 5 + 3) * 2], 6.0f);  // next obs of step 5
  EXPECT_EQ(q.Stats().size, 0u);
  EXPECT_EQ(q.Sample(Spec(10, 5, 20ms), 0, 0, &batch), Status::kNotReady);
}

TEST(QueueTableTest, StaleStepsAreDroppedAndCounted) {
  QueueTable q(Options());
  auto old_chunk = MakeChunk(2, 1, 4, 0, true, {}, /*policy_version=*/3);
  auto fresh = MakeChunk(2, 1, 4, 10, true, {}, /*policy_version=*/5);
  q.Insert(old_chunk.view());
  q.Insert(fresh.view());
  SampleBatch batch;
  ASSERT_EQ(q.Sample(Spec(10, 11), /*policy_version=*/6, /*max_lag=*/1, &batch), Status::kOk);
  ASSERT_EQ(batch.batch_size, 1u);
  EXPECT_EQ(batch.policy_versions[0], 5u);
  EXPECT_EQ(batch.lengths[0], 4u);
  EXPECT_EQ(q.Stats().stale_dropped, 4u);
}

// True once `waits` Sample calls have had to wait (a call is counted when its wait starts),
// within 10 s.
bool WaitsReach(QueueTable& q, uint64_t waits) {
  const auto until = std::chrono::steady_clock::now() + 10s;
  while (q.Stats().rate_limiter_waits < waits) {
    if (std::chrono::steady_clock::now() > until) return false;
    std::this_thread::sleep_for(1ms);
  }
  return true;
}

TEST(QueueTableTest, SampleWaitsForInsertAndCloseCancels) {
  QueueTable q(Options());
  const uint64_t waits_before = q.Stats().rate_limiter_waits;
  auto waiter = std::async(std::launch::async, [&] {
    SampleBatch b;
    return q.Sample(Spec(4, 3, 10s), 0, 0, &b);
  });
  // Insert only once the sampler is waiting (counted when its wait starts).
  ASSERT_TRUE(WaitsReach(q, waits_before + 1));
  EXPECT_EQ(waiter.wait_for(0ms), std::future_status::timeout);
  auto c = MakeChunk(2, 1, 2, 0);
  q.Insert(c.view());
  ASSERT_EQ(waiter.wait_for(5s), std::future_status::ready);
  EXPECT_EQ(waiter.get(), Status::kOk);
  auto closed = std::async(std::launch::async, [&] {
    SampleBatch b;
    return q.Sample(Spec(4, 3, 30s), 0, 0, &b);
  });
  ASSERT_TRUE(WaitsReach(q, waits_before + 2));
  EXPECT_EQ(closed.wait_for(0ms), std::future_status::timeout);
  q.Close();
  ASSERT_EQ(closed.wait_for(5s), std::future_status::ready);
  EXPECT_EQ(closed.get(), Status::kClosed);
}

TEST(QueueTableTest, OverflowDropsOldestAndMalformedAreCounted) {
  QueueTable q(Options(10));
  for (int i = 0; i < 4; ++i) {
    auto c = MakeChunk(2, 1, 4, 10.0f * i);
    q.Insert(c.view());
  }
  TableStats s = q.Stats();
  EXPECT_EQ(s.size, 10u);
  EXPECT_EQ(s.evicted, 6u);
  auto bad = MakeChunk(2, 1, 4, 0);
  bad.flags[3] = 99;
  EXPECT_EQ(q.Insert(bad.view()).reason, RejectReason::kFlags);
  EXPECT_EQ(q.Stats().rejects[static_cast<int>(RejectReason::kFlags)], 1u);
  SampleBatch batch;
  EXPECT_EQ(q.Sample(Spec(1, 3), 0, 0, &batch), Status::kOk);
  EXPECT_EQ(batch.keys[0], 6u);  // the oldest kept step
  SampleSpec demo = Spec(1, 3);
  demo.min_demo_fraction = 0.5f;
  EXPECT_EQ(q.Sample(demo, 0, 0, &batch), Status::kBadRequest);
}

}  // namespace
}  // namespace apprentice::replay
