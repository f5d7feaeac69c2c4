// The sharded sample client against two real replay services (shards) over loopback DDS: each
// shard gets only its actors' chunks, batches mix the shards in proportion to their priority
// mass, and priority updates go back to the shard that owns each key.
#include "learner/sharded_sample_client.h"

#include <gtest/gtest.h>

#include <thread>

#include "core/dds/node.h"
#include "core/dds/writer.h"
#include "core/replay/shards.h"
#include "replay_server/replay_service.h"
#include "tests/common/subprocess.h"
#include "tests/dds/sample_builders.h"
#include "tests/learner/small_replay_service.h"

namespace apprentice::learner {
namespace {

using namespace std::chrono_literals;

TEST(ShardedSampleClient, SplitsByMassAndRoutesPrioritiesToTheOwningShard) {
  const std::string run = apprentice::testing::UniqueRunId("learner-shards");
  constexpr int kShards = 2;
  std::vector<std::unique_ptr<dds::Node>> server_nodes;
  std::vector<std::unique_ptr<replay::ReplayService>> services;
  for (int k = 0; k < kShards; ++k) {
    server_nodes.push_back(std::make_unique<dds::Node>(
        dds::NodeOptions{0, run, replay::ShardSenderId("replay", k, kShards),
                         replay::ShardServerPartitions(run, k, kShards)}));
    services.push_back(std::make_unique<replay::ReplayService>(
        *server_nodes[k], apprentice::testing::SmallReplayServiceConfig()));
    services[k]->Start();
  }
  // Shard 0 gets three times the steps of shard 1; shard 1's observations are offset by 100.
  dds::Node actor_node({0, run, "actor-0"});
  const int chunks_of[kShards] = {12, 4};
  for (int k = 0; k < kShards; ++k) {
    dds::QosOptions q;
    q.partitions = {run, replay::ShardPartition(run, k, kShards)};
    dds::Writer<dds::TrajectoryChunk> writer(
        actor_node, dds::TopicTraits<dds::TrajectoryChunk>::kName, dds::TopicKind::kStream, q);
    ASSERT_TRUE(writer.WaitForReaders(1, 5s));
    apprentice::testing::ChunkBuilder chunk;
    for (int e = 0; e < chunks_of[k]; ++e) {
      dds::TrajectoryChunk& c = chunk.Build(100.0f * k + e, true);
      c.episode_id = static_cast<uint64_t>(e);
      writer.Write(c);
    }
    ASSERT_TRUE(writer.WaitForAcks(5s));
  }
  const uint64_t steps = apprentice::testing::ChunkBuilder{}.steps;
  for (int k = 0; k < kShards; ++k) {
    const auto deadline = std::chrono::steady_clock::now() + 5s;
    while (services[k]->table("prioritized")->Stats().size < chunks_of[k] * steps &&
           std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(20ms);
    // Each shard holds its own actors' steps, none of the other shard's.
    EXPECT_EQ(services[k]->table("prioritized")->Stats().size, chunks_of[k] * steps) << k;
  }

  dds::Node node({0, run, "learner"});
  SampleClientOptions co;
  co.obs_dim = 11;
  co.act_dim = 3;
  co.replay_id = "replay";
  ShardedSampleOptions so;
  so.shards = kShards;
  so.run = run;
  so.min_size_to_sample = 16;
  so.beta0 = 0.4;
  SampleSpec spec;
  spec.batch_size = 32;
  spec.sequence_length = 3;
  spec.timeout_ms = 300;
  ShardedSampleClient client(node, co, so, spec);
  replay::SampleBatch batch;
  // Until both shards have reported their masses (stats come once a second) the split leaves
  // out the silent one: warm up, then count from there.
  const auto warm_until = std::chrono::steady_clock::now() + 10s;
  while (std::chrono::steady_clock::now() < warm_until &&
         !(client.figures()[0].mass > 0 && client.figures()[1].mass > 0))
    client.Next(&batch, 500ms);
  const std::vector<ShardFigures> before = client.figures();
  ASSERT_GT(before[1].mass, 0.0) << "shard 1 never reported its mass";
  int batches = 0;
  uint64_t rows_from_1 = 0;
  const auto deadline = std::chrono::steady_clock::now() + 30s;
  while (batches < 60 && std::chrono::steady_clock::now() < deadline) {
    if (client.Next(&batch, 500ms) != NextStatus::kOk) continue;
    ++batches;
    ASSERT_EQ(batch.batch_size, 32u);
    for (uint32_t i = 0; i < batch.batch_size; ++i) {
      if (batch.observations[size_t{i} * 3 * 11] >= 100.0f) ++rows_from_1;
      EXPECT_GT(batch.importance_weights[i], 0.0f);
      EXPECT_LE(batch.importance_weights[i], 1.0f);
    }
    // Priorities: every row of shard 1 gets 5, of shard 0 gets 0.5.
    std::vector<float> p(batch.batch_size);
    for (uint32_t i = 0; i < batch.batch_size; ++i)
      p[i] = batch.observations[size_t{i} * 3 * 11] >= 100.0f ? 5.0f : 0.5f;
    client.SendPriorities(batch, p, static_cast<uint64_t>(batches));
  }
  ASSERT_EQ(batches, 60);
  std::vector<ShardFigures> f = client.figures();
  const uint64_t sent[kShards] = {f[0].priority_keys, f[1].priority_keys};
  for (int k = 0; k < kShards; ++k) {  // the 60 batches alone
    f[k].rows -= before[k].rows;
    f[k].expected_rows -= before[k].expected_rows;
  }
  EXPECT_EQ(f[1].rows, rows_from_1);  // the client's row→shard map agrees with the data
  EXPECT_EQ(f[0].rows + f[1].rows, 60u * 32);
  // The split follows the masses (which the priorities above change as it goes): the rows taken
  // from each shard match Σ B·m_k/M within 0.05 of the rows (about 5 standard errors).
  const double total = static_cast<double>(f[0].rows + f[1].rows);
  EXPECT_NEAR(f[1].rows / total, f[1].expected_rows / total, 0.05);
  EXPECT_GT(f[0].rows, 0u);
  EXPECT_GT(f[1].rows, 0u);
  EXPECT_EQ(f[0].priority_keys, f[0].rows);
  EXPECT_EQ(f[1].priority_keys, f[1].rows);
  // Every key went back to its own shard: applied there, none unknown.
  for (int k = 0; k < kShards; ++k) {
    const auto until = std::chrono::steady_clock::now() + 5s;
    while (services[k]->table("prioritized")->Stats().priority_updates < sent[k] &&
           std::chrono::steady_clock::now() < until)
      std::this_thread::sleep_for(20ms);
    const replay::TableStats st = services[k]->table("prioritized")->Stats();
    EXPECT_EQ(st.priority_updates, sent[k]) << k;
    EXPECT_EQ(st.invalid_priority_updates, 0u) << k;
  }
  const SampleClientCounters c = client.counters();
  EXPECT_EQ(c.rejected + c.unsolicited + c.foreign, 0u);
  client.Close();
  for (auto& s : services) s->Stop();
}

}  // namespace
}  // namespace apprentice::learner
