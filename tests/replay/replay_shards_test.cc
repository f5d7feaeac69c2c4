// The run-wide rate limiter of a sharded run over loopback DDS: two replay services (shards 0
// and 1 of one run) exchange their rate-limiter counts, and each admits inserts and samples on
// the run's counts, not on its own (replay_server/rate_limiter.h, "Shards"); counts from a sender
// that is not a peer shard, or for another shard layout, are counted and dropped.
#include <gtest/gtest.h>

#include <chrono>
#include <functional>
#include <memory>
#include <thread>

#include "core/dds/node.h"
#include "core/dds/writer.h"
#include "core/replay/shards.h"
#include "replay_server/replay_service.h"
#include "tests/common/subprocess.h"
#include "tests/replay/test_util.h"

namespace apprentice::replay {
namespace {

using namespace std::chrono_literals;
using testing::MakeChunk;

constexpr int kShards = 2;

ReplayServiceConfig ShardConfig(int shard) {
  ReplayServiceConfig c;
  c.obs_dim = 2;
  c.act_dim = 1;
  TableOptions t;
  t.obs_dim = 2;
  t.act_dim = 1;
  t.capacity = 1000;
  t.max_chunk_steps = 5;
  t.max_batch_size = 5;
  t.max_sequence_length = 2;
  // spi 1, min size 10 per shard, buffer 10: the run's diff range is [10, 30] (2 · 10 ∓ 10);
  // one shard alone would have [0, 20].
  t.rate_limiter.samples_per_insert = 1.0;
  t.rate_limiter.min_size_to_sample = 10;
  t.rate_limiter.error_buffer = 10.0;
  c.tables.push_back(t);
  c.shard = shard;
  c.shards = kShards;
  c.replay_id = "replay";
  return c;
}

bool WaitFor(const std::function<bool()>& done, std::chrono::milliseconds timeout = 10s) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!done()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(5ms);
  }
  return true;
}

class ReplayShardsTest : public ::testing::Test {
 protected:
  ReplayShardsTest() : run_(apprentice::testing::UniqueRunId("replay-shards")) {
    for (int k = 0; k < kShards; ++k) {
      nodes_.push_back(std::make_unique<dds::Node>(dds::NodeOptions{
          0, run_, ShardSenderId("replay", k, kShards), ShardServerPartitions(run_, k, kShards)}));
      services_.push_back(std::make_unique<ReplayService>(*nodes_[k], ShardConfig(k)));
      services_[k]->Start();
    }
  }
  Table& table(int k) { return *services_[k]->table("prioritized"); }
  Status Insert(int k, std::chrono::milliseconds timeout = 2s) {
    const auto chunk = MakeChunk(2, 1, 5, static_cast<float>(next_++));
    return table(k).Insert(chunk.view(), timeout).status;
  }
  Status Sample(int k, std::chrono::milliseconds timeout = 2s) {
    SampleSpec spec;
    spec.batch_size = 5;
    spec.sequence_length = 2;
    spec.timeout = timeout;
    SampleBatch batch;
    return table(k).Sample(spec, &batch);
  }

  std::string run_;
  std::vector<std::unique_ptr<dds::Node>> nodes_;
  std::vector<std::unique_ptr<ReplayService>> services_;
  int next_ = 0;
};

TEST_F(ReplayShardsTest, EachShardLimitsOnTheRunsCounts) {
  // Fill-up: 10 steps each, no limit.
  for (int k = 0; k < kShards; ++k) {
    ASSERT_EQ(Insert(k), Status::kOk);
    ASSERT_EQ(Insert(k), Status::kOk);
  }
  for (int k = 0; k < kShards; ++k)
    ASSERT_TRUE(WaitFor([&] { return table(k).Stats().peer_inserts == 10; }))
        << "shard " << k << " never heard its peer's counts";
  // The run's diff is 20; shard 0 takes the run up to its maximum, 30.
  ASSERT_EQ(Insert(0), Status::kOk);
  ASSERT_EQ(Insert(0), Status::kOk);
  ASSERT_TRUE(WaitFor([&] { return table(1).Stats().peer_inserts == 20; }));
  // Shard 1 has room of its own (its diff is 10 of [0, 20]) but the run has none.
  EXPECT_EQ(Insert(1, 300ms), Status::kRejected);
  // Shard 1 may serve the run's 20 samples of room, though it holds only 10 steps itself.
  for (int b = 0; b < 4; ++b) ASSERT_EQ(Sample(1), Status::kOk) << "batch " << b;
  EXPECT_EQ(Sample(1, 300ms), Status::kNotReady);
  ASSERT_TRUE(WaitFor([&] { return table(0).Stats().peer_samples == 20; }));
  // Shard 0 has not been sampled at all, but the run is at its minimum: no sample; inserts again.
  EXPECT_EQ(Sample(0, 300ms), Status::kNotReady);
  EXPECT_EQ(Insert(1), Status::kOk);
  const TableStats s0 = table(0).Stats();
  EXPECT_EQ(s0.limiter_inserts, 20u);
  EXPECT_EQ(s0.limiter_samples, 0u);
  EXPECT_DOUBLE_EQ(s0.rate_limiter_diff, 20.0 + static_cast<double>(s0.peer_inserts) -
                                             static_cast<double>(s0.peer_samples));
}

TEST_F(ReplayShardsTest, CountsFromStrangersAreDropped) {
  ASSERT_EQ(Insert(1), Status::kOk);
  ASSERT_TRUE(WaitFor([&] { return table(0).Stats().peer_inserts == 5; }));
  dds::Node stranger({0, run_, "intruder"});
  dds::Node impostor({0, run_, ShardSenderId("replay", 1, kShards)});
  dds::Writer<dds::ReplayLimiterCounts> from_stranger(stranger), from_impostor(impostor);
  ASSERT_TRUE(from_stranger.WaitForReaders(2, 5s));
  ASSERT_TRUE(from_impostor.WaitForReaders(2, 5s));
  const uint64_t before = services_[0]->dds_rejects().Total();
  dds::ReplayLimiterCounts forged{};
  dds::SetString(forged.table, "prioritized");
  forged.shard = 1;
  forged.shards = kShards;
  forged.inserts = 1'000'000;  // would open the run to a million samples
  for (int i = 0; i < 20; ++i) {
    from_stranger.Write(forged);  // not replay-1
    from_impostor.Write(forged);  // replay-1's id, but not the writer shard 0 pinned
    std::this_thread::sleep_for(10ms);
  }
  forged.shards = 3;  // another layout
  from_stranger.Write(forged);
  ASSERT_TRUE(WaitFor([&] { return services_[0]->dds_rejects().Total() >= before + 41; }))
      << services_[0]->dds_rejects().Total() - before << " rejected";
  EXPECT_GE(services_[0]->dds_rejects().Get(RejectReason::kUnknownSender), 40u);
  EXPECT_GE(services_[0]->dds_rejects().Get(RejectReason::kBadField), 1u);
  EXPECT_EQ(table(0).Stats().peer_inserts, 5u);
}

}  // namespace
}  // namespace apprentice::replay
