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
  ASSERT_TRUE(WaitFor([&] { return table(0).Stats().peer_inserts == 15; }));
  EXPECT_EQ(table(0).Stats().limiter_inserts, 20u);
  EXPECT_EQ(table(0).Stats().limiter_samples, 0u);
}

// A shard whose peer never shows up (it died before this one was resumed, say) admits nothing
// past its fill-up until the grace period is over, then goes on with its own counts.
TEST(ReplayShardsAloneTest, WaitsToHearItsPeerThenGoesOn) {
  const std::string run = apprentice::testing::UniqueRunId("replay-shard-alone");
  dds::Node node(
      {0, run, ShardSenderId("replay", 0, kShards), ShardServerPartitions(run, 0, kShards)});
  ReplayServiceConfig c = ShardConfig(0);
  c.peer_grace = 1500ms;
  ReplayService service(node, c);
  service.Start();
  Table& t = *service.table("prioritized");
  auto insert = [&](std::chrono::milliseconds timeout) {
    const auto chunk = MakeChunk(2, 1, 5, 0.0f);
    return t.Insert(chunk.view(), timeout).status;
  };
  const auto start = std::chrono::steady_clock::now();
  ASSERT_EQ(insert(1s), Status::kOk);  // the fill-up needs no peer
  ASSERT_EQ(insert(1s), Status::kOk);
  EXPECT_EQ(insert(200ms), Status::kRejected) << "admitted before the peer was heard";
  // After the grace period: the run's diff from its own counts, 10 of [10, 30].
  ASSERT_EQ(insert(5s), Status::kOk);
  EXPECT_GE(std::chrono::steady_clock::now() - start, 1400ms) << "admitted before the grace ended";
  ASSERT_EQ(insert(5s), Status::kOk);
  SampleSpec spec;
  spec.batch_size = 5;
  spec.sequence_length = 2;
  spec.timeout = 2s;
  SampleBatch batch;
  EXPECT_EQ(t.Sample(spec, &batch), Status::kOk);
  service.Stop();
}

TEST_F(ReplayShardsTest, CountsFromStrangersAreDropped) {
  ASSERT_EQ(Insert(1), Status::kOk);
  ASSERT_TRUE(WaitFor([&] { return table(0).Stats().peer_inserts == 5; }));
  dds::Node stranger({0, run_, "intruder"});
  dds::Node impostor({0, run_, ShardSenderId("replay", 1, kShards)});
  dds::Writer<dds::ReplayLimiterCounts> from_stranger(stranger), from_impostor(impostor);
  ASSERT_TRUE(from_stranger.WaitForReaders(2, 5s));
  ASSERT_TRUE(from_impostor.WaitForReaders(2, 5s));
  const dds::RejectCounters& rejects = services_[0]->dds_rejects();
  const uint64_t unknown_before = rejects.Get(RejectReason::kUnknownSender);
  const uint64_t bad_before = rejects.Get(RejectReason::kBadField);
  dds::ReplayLimiterCounts forged{};
  dds::SetString(forged.table, "prioritized");
  forged.shard = 1;
  forged.inserts = 1'000'000;  // would open the run to a million samples
  // Best effort: write until shard 0 has counted them (a loaded machine may drop some).
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  while (std::chrono::steady_clock::now() < deadline &&
         (rejects.Get(RejectReason::kUnknownSender) < unknown_before + 2 ||
          rejects.Get(RejectReason::kBadField) == bad_before)) {
    forged.shards = kShards;
    from_stranger.Write(forged);  // not replay-1
    from_impostor.Write(forged);  // replay-1's id, but not the writer shard 0 pinned
    forged.shards = 3;            // another layout
    from_stranger.Write(forged);
    std::this_thread::sleep_for(20ms);
  }
  EXPECT_GE(rejects.Get(RejectReason::kUnknownSender), unknown_before + 2);
  EXPECT_GT(rejects.Get(RejectReason::kBadField), bad_before);
  std::this_thread::sleep_for(100ms);  // the real replay-1's counts keep coming meanwhile
  EXPECT_EQ(table(0).Stats().peer_inserts, 5u);
}

}  // namespace
}  // namespace apprentice::replay
