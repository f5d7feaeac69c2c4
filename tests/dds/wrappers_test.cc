// The DDS wrappers within one process: round trips, timeouts, Close(), partitions, QoS kinds.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "core/common/error.h"
#include "core/dds/node.h"
#include "core/dds/reader.h"
#include "core/dds/writer.h"
#include "tests/common/subprocess.h"
#include "tests/dds/sample_builders.h"

namespace apprentice::dds {
namespace {

using namespace std::chrono_literals;

TEST(DdsWrappersTest, ChunkRoundTripStampsHeader) {
  const std::string run = testing::UniqueRunId("roundtrip");
  Node node({0, run, "actor-0"});
  Reader<TrajectoryChunk> reader(node);
  Writer<TrajectoryChunk> writer(node);
  ASSERT_TRUE(writer.WaitForReaders(1, 5s));
  testing::ChunkBuilder b;
  ASSERT_EQ(writer.Write(b.Build(3.0f)), WriteResult::kOk);
  ASSERT_EQ(writer.Write(b.Build(4.0f)), WriteResult::kOk);
  std::vector<uint64_t> seqs;
  std::vector<float> first_obs;
  const auto deadline = std::chrono::steady_clock::now() + 5s;
  while (seqs.size() < 2 && std::chrono::steady_clock::now() < deadline) {
    if (!reader.Wait(100ms)) continue;
    reader.Take([&](const TrajectoryChunk& c) {
      EXPECT_EQ(GetString(c.header.run_id), run);
      EXPECT_EQ(GetString(c.header.sender_id), "actor-0");
      EXPECT_EQ(c.header.incarnation, node.incarnation());
      EXPECT_GT(c.header.stamp_ns, 0);
      seqs.push_back(c.header.seq);
      first_obs.push_back(c.observations._buffer[0]);
      EXPECT_EQ(c.observations._length, 88u);
    });
  }
  EXPECT_EQ(seqs, (std::vector<uint64_t>{1, 2}));
  EXPECT_EQ(first_obs, (std::vector<float>{3.0f, 4.0f}));
}

TEST(DdsWrappersTest, WaitTimesOutWithoutData) {
  Node node({0, testing::UniqueRunId("timeout"), "x"});
  Reader<Control> reader(node);
  const auto start = std::chrono::steady_clock::now();
  EXPECT_FALSE(reader.Wait(150ms));
  const auto elapsed = std::chrono::steady_clock::now() - start;
  EXPECT_GE(elapsed, 140ms);
  EXPECT_LT(elapsed, 3s);
}

TEST(DdsWrappersTest, CloseWakesAWaitingThread) {
  Node node({0, testing::UniqueRunId("close"), "x"});
  Reader<Control> reader(node);
  std::atomic<bool> returned{false};
  std::thread waiter([&] {
    EXPECT_FALSE(reader.Wait(30s));
    returned = true;
  });
  std::this_thread::sleep_for(50ms);
  reader.Close();
  waiter.join();
  EXPECT_TRUE(returned);
  EXPECT_FALSE(reader.Wait(10s));  // closed readers return at once
}

TEST(DdsWrappersTest, RunsAreIsolatedByPartition) {
  const std::string run_a = testing::UniqueRunId("run-a"), run_b = testing::UniqueRunId("run-b");
  Node a({0, run_a, "a"});
  Node b({0, run_b, "b"});
  Reader<Control> reader_b(b);
  Writer<Control> writer_a(a);
  EXPECT_FALSE(writer_a.WaitForReaders(1, 300ms));
  auto c = testing::MakeControl(apprentice_msg_CONTROL_PAUSE);
  writer_a.Write(c);
  EXPECT_FALSE(reader_b.Wait(300ms));
}

TEST(DdsWrappersTest, LatestKindKeepsOnlyTheNewestForLateReaders) {
  Node node({0, testing::UniqueRunId("latest"), "learner"});
  Writer<PolicyWeights> writer(node);
  testing::WeightsBuilder b;
  for (uint64_t v = 1; v <= 5; ++v) writer.Write(b.Build(v));
  Reader<PolicyWeights> late(node);  // created after the writes
  std::vector<uint64_t> versions;
  const auto deadline = std::chrono::steady_clock::now() + 5s;
  while (versions.empty() && std::chrono::steady_clock::now() < deadline)
    if (late.Wait(100ms)) late.Take([&](const PolicyWeights& w) { versions.push_back(w.version); });
  EXPECT_EQ(versions, (std::vector<uint64_t>{5}));
}

TEST(DdsWrappersTest, StreamKindBlocksThenTimesOutWhenReaderIsFull) {
  Node node({0, testing::UniqueRunId("flow"), "actor"});
  QosOptions tight;
  tight.stream_max_samples = 4;
  tight.max_blocking = 200ms;
  Reader<TrajectoryChunk> reader(node, TopicTraits<TrajectoryChunk>::kName, TopicKind::kStream, tight);
  Writer<TrajectoryChunk> writer(node, TopicTraits<TrajectoryChunk>::kName, TopicKind::kStream, tight);
  ASSERT_TRUE(writer.WaitForReaders(1, 5s));
  testing::ChunkBuilder b;
  int ok = 0, timeouts = 0;
  for (int i = 0; i < 64 && timeouts == 0; ++i)
    (writer.Write(b.Build(static_cast<float>(i))) == WriteResult::kOk ? ok : timeouts)++;
  // The reader never takes: the writer must eventually report flow control, not drop silently.
  EXPECT_GE(ok, 4);
  EXPECT_EQ(timeouts, 1);
  // Once the reader drains, writing succeeds again and nothing accepted was lost.
  size_t taken = 0;
  const auto deadline = std::chrono::steady_clock::now() + 5s;
  while (taken < static_cast<size_t>(ok) && std::chrono::steady_clock::now() < deadline) {
    reader.Wait(50ms);
    taken += reader.Take([](const TrajectoryChunk&) {});
  }
  EXPECT_EQ(taken, static_cast<size_t>(ok));
}

TEST(DdsWrappersTest, BadIdentifiersAreInvalidArguments) {
  EXPECT_THROW(Node({0, "", "x"}), Error);
  EXPECT_THROW(Node({0, "run", std::string(100, 'x')}), Error);
}

}  // namespace
}  // namespace apprentice::dds
