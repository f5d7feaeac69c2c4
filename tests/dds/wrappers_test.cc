// The DDS wrappers within one process: round trips, timeouts, Close(), partitions, QoS kinds.
#include <gtest/gtest.h>

#include <chrono>
#include <future>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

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
  std::promise<void> started;
  auto waiter = std::async(std::launch::async, [&] {
    started.set_value();
    return reader.Wait(30s);
  });
  started.get_future().wait();
  // The call has started and not returned: it is waiting (nothing else could end it).
  ASSERT_EQ(waiter.wait_for(20ms), std::future_status::timeout);
  const auto t0 = std::chrono::steady_clock::now();
  reader.Close();
  ASSERT_EQ(waiter.wait_for(10s), std::future_status::ready) << "Close() did not end the wait";
  EXPECT_FALSE(waiter.get());
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 10s);
  const auto t1 = std::chrono::steady_clock::now();
  EXPECT_FALSE(reader.Wait(10s));  // closed readers return at once
  EXPECT_LT(std::chrono::steady_clock::now() - t1, 5s);
}

// Wake() ends one wait early (the learner's sample loop relies on it to send the next request as
// soon as a batch is taken); it is consumed by that wait, and data still reads as data.
TEST(DdsWrappersTest, WakeEndsOneWaitAndIsConsumed) {
  Node node({0, testing::UniqueRunId("wake"), "x"});
  Reader<Control> reader(node);
  Writer<Control> writer(node);
  std::promise<void> started;
  auto waiter = std::async(std::launch::async, [&] {
    started.set_value();
    return reader.Wait(30s);
  });
  started.get_future().wait();
  ASSERT_EQ(waiter.wait_for(20ms), std::future_status::timeout);  // started, still waiting
  reader.Wake();
  ASSERT_EQ(waiter.wait_for(10s), std::future_status::ready) << "Wake() did not end the wait";
  EXPECT_FALSE(waiter.get());  // no data: false, as after a timeout
  const auto again = std::chrono::steady_clock::now();
  EXPECT_FALSE(reader.Wait(200ms));  // the wake was used up: this one runs to its timeout
  EXPECT_GE(std::chrono::steady_clock::now() - again, 190ms);
  reader.Wake();
  ASSERT_TRUE(writer.WaitForReaders(1, 5s));
  Control stop = testing::MakeControl(apprentice_msg_CONTROL_STOP);
  writer.Write(stop);
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  bool got = false;
  while (!got && std::chrono::steady_clock::now() < deadline) got = reader.Wait(1s);
  EXPECT_TRUE(got);
  EXPECT_EQ(reader.Take([](const Control&) {}), 1u);
}

// A bulk-topic reader coalesces wake-ups (core/dds/reader.h): it may linger after a wake-up,
// but a stream written faster than it takes still arrives whole and in order, and a Wake() given
// before the wait still ends it (the lingering path checks for samples first).
TEST(DdsWrappersTest, CoalescingReaderDeliversAStreamWholeAndStillWakes) {
  Node node({0, testing::UniqueRunId("coalesce"), "actor-0"});
  Reader<TrajectoryChunk> reader(node, TopicTraits<TrajectoryChunk>::kName,
                                 TopicTraits<TrajectoryChunk>::kKind, {}, 8);
  reader.Wake();
  auto woken = std::async(std::launch::async, [&] { return reader.Wait(30s); });
  ASSERT_EQ(woken.wait_for(10s), std::future_status::ready) << "a Wake() given first was lost";
  EXPECT_FALSE(woken.get());

  Writer<TrajectoryChunk> writer(node);
  ASSERT_TRUE(writer.WaitForReaders(1, 5s));
  constexpr int kChunks = 400;
  auto written = std::async(std::launch::async, [&] {
    testing::ChunkBuilder b;
    int ok = 0;
    for (int i = 0; i < kChunks; ++i)
      ok += writer.Write(b.Build(static_cast<float>(i))) == WriteResult::kOk;
    return ok;
  });
  std::vector<uint64_t> seqs;
  const auto deadline = std::chrono::steady_clock::now() + 30s;
  while (seqs.size() < static_cast<size_t>(kChunks) &&
         std::chrono::steady_clock::now() < deadline) {
    if (reader.Wait(100ms))
      reader.Take([&](const TrajectoryChunk& c) { seqs.push_back(c.header.seq); });
  }
  ASSERT_EQ(written.get(), kChunks);
  ASSERT_EQ(seqs.size(), static_cast<size_t>(kChunks));
  for (int i = 0; i < kChunks; ++i) EXPECT_EQ(seqs[i], static_cast<uint64_t>(i + 1));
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
  Reader<TrajectoryChunk> reader(node, TopicTraits<TrajectoryChunk>::kName, TopicKind::kStream,
                                 tight);
  Writer<TrajectoryChunk> writer(node, TopicTraits<TrajectoryChunk>::kName, TopicKind::kStream,
                                 tight);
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

TEST(DdsWrappersTest, TakeReusesItsBuffersAcrossSampleSizes) {
  Node node({0, testing::UniqueRunId("reuse"), "actor-0"});
  Reader<TrajectoryChunk> reader(node, TopicTraits<TrajectoryChunk>::kName,
                                 TopicTraits<TrajectoryChunk>::kKind, {}, 2);
  Writer<TrajectoryChunk> writer(node);
  ASSERT_TRUE(writer.WaitForReaders(1, 5s));
  testing::ChunkBuilder b;
  const std::vector<uint32_t> steps{8, 64, 3, 64, 1};
  std::vector<uint32_t> lengths;
  std::vector<float> last_obs;
  for (size_t i = 0; i < steps.size(); ++i) {
    b.steps = steps[i];
    ASSERT_EQ(writer.Write(b.Build(static_cast<float>(i))), WriteResult::kOk);
    const auto deadline = std::chrono::steady_clock::now() + 5s;
    while (lengths.size() <= i && std::chrono::steady_clock::now() < deadline) {
      if (!reader.Wait(100ms)) continue;
      reader.Take([&](const TrajectoryChunk& c) {
        lengths.push_back(c.num_steps);
        EXPECT_EQ(c.observations._length, c.num_steps * 11);
        EXPECT_EQ(c.actions._length, c.num_steps * 3);
        last_obs.push_back(c.observations._buffer[c.observations._length - 1]);
      });
    }
  }
  EXPECT_EQ(lengths, steps);
  for (size_t i = 0; i < steps.size() && i < last_obs.size(); ++i)
    EXPECT_FLOAT_EQ(last_obs[i],
                    static_cast<float>(i) + 0.001f * static_cast<float>(steps[i] * 11 - 1));
}

TEST(DdsWrappersTest, ListenDeliversEverythingInOrderUntilStopped) {
  Node node({0, testing::UniqueRunId("listen"), "actor-0"});
  Reader<TrajectoryChunk> reader(node, TopicTraits<TrajectoryChunk>::kName,
                                 TopicTraits<TrajectoryChunk>::kKind, {}, 16);
  Writer<TrajectoryChunk> writer(node);
  ASSERT_TRUE(writer.WaitForReaders(1, 5s));
  testing::ChunkBuilder b;
  // Already waiting when Listen() starts: delivered too.
  ASSERT_EQ(writer.Write(b.Build(0.0f)), WriteResult::kOk);
  std::mutex mutex;
  std::vector<uint64_t> seqs;
  reader.Listen([&](const TrajectoryChunk& c) {
    std::lock_guard lock(mutex);
    seqs.push_back(c.header.seq);
    if (c.header.seq == 7) throw std::runtime_error("counted, not fatal");
  });
  for (int i = 1; i < 100; ++i)
    ASSERT_EQ(writer.Write(b.Build(static_cast<float>(i))), WriteResult::kOk);
  const auto deadline = std::chrono::steady_clock::now() + 5s;
  for (;;) {
    {
      std::lock_guard lock(mutex);
      if (seqs.size() >= 100 || std::chrono::steady_clock::now() > deadline) break;
    }
    std::this_thread::sleep_for(10ms);
  }
  reader.StopListening();
  {
    std::lock_guard lock(mutex);
    ASSERT_EQ(seqs.size(), 100u);
    for (size_t i = 0; i < seqs.size(); ++i) EXPECT_EQ(seqs[i], i + 1);
  }
  EXPECT_EQ(reader.listener_errors(), 1u);
  // After StopListening, samples wait for Take again.
  ASSERT_EQ(writer.Write(b.Build(100.0f)), WriteResult::kOk);
  size_t taken = 0;
  const auto until = std::chrono::steady_clock::now() + 5s;
  while (taken == 0 && std::chrono::steady_clock::now() < until)
    if (reader.Wait(100ms))
      taken += reader.Take([](const TrajectoryChunk& c) { EXPECT_EQ(c.header.seq, 101u); });
  EXPECT_EQ(taken, 1u);
  std::lock_guard lock(mutex);
  EXPECT_EQ(seqs.size(), 100u);
}

TEST(DdsWrappersTest, BatchingWriterFlushesAndOtherWritersStillSendEachWrite) {
  Node node({0, testing::UniqueRunId("batch"), "actor-0"});
  Reader<TrajectoryChunk> chunks(node);
  Reader<Control> control(node);
  QosOptions batched;
  batched.write_batching = true;
  Writer<TrajectoryChunk> chunk_writer(node, TopicTraits<TrajectoryChunk>::kName,
                                       TopicKind::kStream, batched);
  Writer<Control> control_writer(node);  // created after batching was switched on
  EXPECT_TRUE(chunk_writer.batching());
  EXPECT_FALSE(control_writer.batching());
  ASSERT_TRUE(chunk_writer.WaitForReaders(1, 5s));
  ASSERT_TRUE(control_writer.WaitForReaders(1, 5s));
  testing::ChunkBuilder b;
  for (int i = 0; i < 10; ++i)
    ASSERT_EQ(chunk_writer.Write(b.Build(static_cast<float>(i))), WriteResult::kOk);
  chunk_writer.Flush();
  auto c = testing::MakeControl(apprentice_msg_CONTROL_PAUSE);
  ASSERT_EQ(control_writer.Write(c), WriteResult::kOk);
  size_t n_chunks = 0, n_control = 0;
  const auto deadline = std::chrono::steady_clock::now() + 5s;
  while ((n_chunks < 10 || n_control < 1) && std::chrono::steady_clock::now() < deadline) {
    if (chunks.Wait(20ms)) n_chunks += chunks.Take([](const TrajectoryChunk&) {});
    if (control.Wait(20ms)) n_control += control.Take([](const Control&) {});
  }
  EXPECT_EQ(n_chunks, 10u);
  EXPECT_EQ(n_control, 1u);
  EXPECT_TRUE(chunk_writer.WaitForAcks(5s));
}

TEST(DdsWrappersTest, BadIdentifiersAreInvalidArguments) {
  EXPECT_THROW(Node({0, "", "x"}), Error);
  EXPECT_THROW(Node({0, "run", std::string(100, 'x')}), Error);
}

}  // namespace
}  // namespace apprentice::dds
