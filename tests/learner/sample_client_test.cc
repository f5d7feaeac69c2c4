// The sample client against a real replay service over loopback DDS: no requests before a server
// is matched, NOT_READY while the table fills, batches once it has data, prefetch bounded,
// BAD_REQUEST reported, reconfiguration.
#include "learner/sample_client.h"

#include <gtest/gtest.h>

#include <thread>

#include "core/dds/node.h"
#include "core/dds/reader.h"
#include "core/dds/sequence.h"
#include "core/dds/writer.h"
#include "replay_server/replay_service.h"
#include "tests/common/subprocess.h"
#include "tests/dds/sample_builders.h"
#include "tests/learner/small_replay_service.h"

namespace apprentice::learner {
namespace {

using namespace std::chrono_literals;

SampleSpec Spec() {
  SampleSpec s;
  s.table = "prioritized";
  s.batch_size = 4;
  s.sequence_length = 3;
  s.timeout_ms = 200;
  return s;
}

SampleClientOptions Options() {
  SampleClientOptions o;
  o.obs_dim = 11;
  o.act_dim = 3;
  o.prefetch = 2;
  o.reply_grace = 1000ms;
  return o;
}

TEST(SampleClient, SendsNothingWithoutAServer) {
  const std::string run = apprentice::testing::UniqueRunId("learner-sc-none");
  dds::Node node({0, run, "learner-0"});
  SampleClient client(node, Options(), Spec());
  replay::SampleBatch batch;
  EXPECT_EQ(client.Next(&batch, 500ms), NextStatus::kTimeout);
  EXPECT_EQ(client.counters().requests, 0u);
  EXPECT_GT(client.wait_seconds(), 0.4);
  client.Close();
  EXPECT_EQ(client.Next(&batch, 100ms), NextStatus::kClosed);
}

TEST(SampleClient, NotReadyThenBatchesWithBoundedPrefetch) {
  const std::string run = apprentice::testing::UniqueRunId("learner-sc");
  dds::Node server_node({0, run, "replay-0"});
  replay::ReplayService service(server_node, apprentice::testing::SmallReplayServiceConfig());
  service.Start();
  dds::Node node({0, run, "learner-0"});
  SampleClient client(node, Options(), Spec());
  replay::SampleBatch batch;
  // The table is empty: the server answers NOT_READY and the client asks again.
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  while (client.counters().not_ready < 2 && std::chrono::steady_clock::now() < deadline)
    EXPECT_EQ(client.Next(&batch, 100ms), NextStatus::kTimeout);
  ASSERT_GE(client.counters().not_ready, 2u);

  dds::Node actor_node({0, run, "actor-0"});
  dds::Writer<dds::TrajectoryChunk> writer(actor_node);
  ASSERT_TRUE(writer.WaitForReaders(1, 5s));
  apprentice::testing::ChunkBuilder chunk;
  for (uint64_t e = 0; e < 4; ++e) {
    dds::TrajectoryChunk& c = chunk.Build(static_cast<float>(e), true);
    c.episode_id = e;
    writer.Write(c);
  }
  NextStatus st = NextStatus::kTimeout;
  for (int i = 0; i < 100 && st != NextStatus::kOk; ++i) st = client.Next(&batch, 100ms);
  ASSERT_EQ(st, NextStatus::kOk);
  EXPECT_EQ(batch.batch_size, 4u);
  EXPECT_EQ(batch.sequence_length, 3u);
  EXPECT_EQ(batch.observations.size(), 4u * 3 * 11);
  for (uint32_t len : batch.lengths) EXPECT_TRUE(len >= 1 && len <= 2);
  for (int i = 0; i < 20; ++i) ASSERT_EQ(client.Next(&batch, 2s), NextStatus::kOk);
  const SampleClientCounters c = client.counters();
  // Outstanding = written − answered − lost never exceeds the prefetch depth.
  EXPECT_LE(c.requests - c.ok - c.not_ready - c.lost - c.shutting_down, 2u);
  EXPECT_GE(c.ok, 21u);
  EXPECT_EQ(c.rejected, 0u);

  // A request for a table the server does not have comes back BAD_REQUEST, with its message.
  SampleSpec bad = Spec();
  bad.table = "no-such-table";
  client.Reconfigure(bad);
  std::string message;
  st = NextStatus::kTimeout;
  for (int i = 0; i < 50 && st == NextStatus::kTimeout; ++i)
    st = client.Next(&batch, 100ms, &message);
  EXPECT_EQ(st, NextStatus::kBadRequest);
  EXPECT_NE(message.find("no-such-table"), std::string::npos) << message;
  // Reconfiguring back recovers; longer sequences now.
  SampleSpec longer = Spec();
  longer.sequence_length = 5;
  client.Reconfigure(longer);
  ASSERT_EQ(client.Next(&batch, 3s), NextStatus::kOk);
  EXPECT_EQ(batch.sequence_length, 5u);
  client.Close();
  service.Stop();
}

// One BAD_REQUEST that answers the learner's own request id but comes from another participant
// (a stray or forged reply) is counted, never fatal: the learner goes on sampling.
TEST(SampleClient, ASingleForgedBadRequestIsCountedNotFatal) {
  const std::string run = apprentice::testing::UniqueRunId("learner-sc-forged");
  dds::Node server_node({0, run, "replay-0"});
  replay::ReplayService service(server_node, apprentice::testing::SmallReplayServiceConfig());
  service.Start();
  dds::Node actor_node({0, run, "actor-0"});
  dds::Writer<dds::TrajectoryChunk> chunks(actor_node);
  dds::Node node({0, run, "learner-0"});
  SampleClient client(node, Options(), Spec());
  ASSERT_TRUE(chunks.WaitForReaders(1, 5s));
  apprentice::testing::ChunkBuilder chunk;
  for (uint64_t e = 0; e < 4; ++e) {
    dds::TrajectoryChunk& c = chunk.Build(static_cast<float>(e), true);
    c.episode_id = e;
    chunks.Write(c);
  }
  replay::SampleBatch batch;
  NextStatus st = NextStatus::kTimeout;
  for (int i = 0; i < 100 && st != NextStatus::kOk; ++i) st = client.Next(&batch, 100ms);
  ASSERT_EQ(st, NextStatus::kOk);

  // The forger reads the learner's requests and answers each of the next ones BAD_REQUEST.
  dds::Node forger_node({0, run, "intruder-0"});
  dds::Reader<dds::SampleRequest> requests(forger_node);
  dds::Writer<dds::SampleReply> replies(forger_node);
  ASSERT_TRUE(replies.WaitForReaders(1, 5s));
  int forged = 0;
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  while (forged < kBadRequestsToFail - 1 && std::chrono::steady_clock::now() < deadline) {
    requests.Wait(100ms);
    requests.Take([&](const dds::SampleRequest& r) {
      if (forged >= kBadRequestsToFail - 1 || dds::GetString(r.header.sender_id) != "learner-0")
        return;
      dds::SampleReply reply{};
      reply.request_id = r.request_id;
      dds::SetString(reply.requester_id, "learner-0");
      reply.status = apprentice_msg_SAMPLE_BAD_REQUEST;
      dds::SetString(reply.message, "forged");
      replies.Write(reply);
      ++forged;
    });
    ASSERT_NE(client.Next(&batch, 50ms), NextStatus::kBadRequest);
  }
  ASSERT_EQ(forged, kBadRequestsToFail - 1);
  const uint64_t ok_before = client.counters().ok;
  int ok_after = 0;
  for (int i = 0; i < 20; ++i) {
    const NextStatus next = client.Next(&batch, 200ms);
    ASSERT_NE(next, NextStatus::kBadRequest);
    ok_after += next == NextStatus::kOk ? 1 : 0;
  }
  EXPECT_GE(ok_after, 10) << "the learner stopped getting batches after the forged replies";
  const SampleClientCounters c = client.counters();
  EXPECT_GT(c.ok, ok_before);
  // The client is pinned to the server's writer: every forged reply is dropped as foreign, none
  // counts as the server's BAD_REQUEST.
  EXPECT_EQ(c.foreign, static_cast<uint64_t>(forged));
  EXPECT_EQ(c.bad_requests, 0u);
  client.Close();
  service.Stop();
}

}  // namespace
}  // namespace apprentice::learner
