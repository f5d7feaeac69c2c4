// A table used from several threads at once, as the replay service uses it: samples drawn in
// parallel, samples answered while inserts keep evicting rows, priority updates landing on the
// sampled rows (never on the rows that reused their slots), and checkpoints consistent while all
// of that runs. Every wait is on a condition with a generous deadline, never a sleep.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <future>
#include <mutex>
#include <thread>
#include <vector>

#include "replay_server/table.h"
#include "tests/replay/test_util.h"

namespace apprentice::replay {
namespace {

using namespace std::chrono_literals;
using testing::MakeChunk;

constexpr auto kDeadline = 20s;  // only a broken table gets near it

TableOptions Options(size_t capacity) {
  TableOptions o;
  o.obs_dim = 2;
  o.act_dim = 1;
  o.capacity = capacity;
  o.alpha = 1.0;  // weight = priority
  o.max_chunk_steps = 10;
  o.max_batch_size = 256;
  o.max_sequence_length = 4;
  o.rate_limiter.min_size_to_sample = 1;
  return o;
}

SampleSpec Spec(uint32_t batch) {
  SampleSpec s;
  s.batch_size = batch;
  s.sequence_length = 2;
  s.timeout = 10s;
  return s;
}

// Chunks of 10 steps whose reward is their key (the table holds no demos, so keys count from 0).
void InsertChunk(Table& table, uint64_t first_key) {
  auto chunk = MakeChunk(2, 1, 10, static_cast<float>(first_key));
  ASSERT_EQ(table.Insert(chunk.view(), 10s).status, Status::kOk);
}

// Priorities the updating thread sets: below initial_priority (1), so a row that no update
// touched keeps weight 1, and one per key, so a misplaced update shows.
float PriorityOf(uint64_t key) { return 0.25f + static_cast<float>(key % 997) / 2000.0f; }

// Every row's weight is 1 (never updated) or its own key's priority; rewards run with the keys.
void ExpectConsistent(const TableState& s) {
  const StorageSnapshot& st = s.storage;
  const uint64_t rows = st.next_key - st.oldest_key;
  ASSERT_EQ(st.rewards.size(), rows);
  ASSERT_EQ(s.weights.size(), rows);
  EXPECT_EQ(s.stats.total_inserts, st.next_key);
  EXPECT_EQ(s.limiter_inserts, s.stats.total_inserts);
  EXPECT_EQ(s.limiter_samples, s.stats.total_samples);
  for (uint64_t i = 0; i < rows; ++i) {
    const uint64_t key = st.oldest_key + i;
    ASSERT_EQ(st.rewards[i], static_cast<float>(key)) << "row " << i;
    const float w = s.weights[i];
    if (w != 1.0f) {
      ASSERT_FLOAT_EQ(w, PriorityOf(key)) << "key " << key;
    }
  }
}

TEST(TableConcurrencyTest, TwoSamplesAreDrawnInParallel) {
  Table table(Options(1000));
  for (uint64_t k = 0; k < 100; k += 10) InsertChunk(table, k);
  // Each sampler, once inside the shared lock, waits for the other to get there too: with
  // samples served one at a time the first would wait alone until the deadline.
  std::mutex mu;
  std::condition_variable cv;
  int inside = 0;
  std::atomic<int> met{0};
  table.SetSampleHookForTesting([&] {
    std::unique_lock lock(mu);
    ++inside;
    cv.notify_all();
    if (cv.wait_for(lock, kDeadline, [&] { return inside >= 2; })) ++met;
  });
  auto draw = [&] {
    SampleBatch batch;
    return table.Sample(Spec(32), &batch);
  };
  auto a = std::async(std::launch::async, draw);
  auto b = std::async(std::launch::async, draw);
  EXPECT_EQ(a.get(), Status::kOk);
  EXPECT_EQ(b.get(), Status::kOk);
  EXPECT_EQ(met.load(), 2);
  EXPECT_EQ(table.Stats().batches, 2u);
}

TEST(TableConcurrencyTest, SamplesAreAnsweredWhileInsertsKeepEvicting) {
  Table table(Options(1000));
  for (uint64_t k = 0; k < 1000; k += 10) InsertChunk(table, k);
  // An insert backlog without end: the inserter stops only when the samplers are done.
  std::atomic<bool> stop{false};
  std::atomic<uint64_t> inserted{1000};
  std::thread inserter([&] {
    while (!stop) {
      InsertChunk(table, inserted.load());
      inserted += 10;
    }
  });
  // Each sample must return correct rows (reward = key, the next row's observation key + 1)
  // although rows are evicted all the time; and the inserter must move on while they are drawn.
  auto sampler = [&] {
    SampleBatch batch;
    const uint64_t before = inserted.load();
    uint64_t batches = 0;
    while (inserted.load() < before + 2000 || batches < 20) {
      if (table.Sample(Spec(64), &batch) != Status::kOk) return uint64_t{0};
      for (uint32_t i = 0; i < batch.batch_size; ++i) {
        const auto key = static_cast<float>(batch.keys[i]);
        if (batch.rewards[i] != key || batch.observations[i * 2 * 2 + 2] != key + 1.0f)
          return uint64_t{0};
      }
      ++batches;
    }
    return batches;
  };
  auto a = std::async(std::launch::async, sampler);
  auto b = std::async(std::launch::async, sampler);
  const bool a_done = a.wait_for(kDeadline) == std::future_status::ready;
  const bool b_done = b.wait_for(kDeadline) == std::future_status::ready;
  stop = true;
  inserter.join();
  ASSERT_TRUE(a_done && b_done) << "samplers starved by the inserter";
  EXPECT_GE(a.get(), 20u);
  EXPECT_GE(b.get(), 20u);
  EXPECT_GT(table.Stats().evicted, 2000u);
}

TEST(TableConcurrencyTest, PriorityUpdatesAndCheckpointsStayCorrectUnderConcurrency) {
  Table table(Options(500));
  for (uint64_t k = 0; k < 500; k += 10) InsertChunk(table, k);
  std::atomic<bool> stop{false};
  std::atomic<uint64_t> next_key{500};
  std::thread inserter([&] {
    while (!stop) {
      InsertChunk(table, next_key.load());
      next_key += 10;
    }
  });
  // Sample, then update the sampled keys a little later: by then many have been evicted and their
  // slots reused, and those updates must be counted as evicted, not applied to the new rows.
  std::atomic<uint64_t> applied{0}, evicted{0};
  auto learner = [&] {
    SampleBatch batch;
    std::vector<uint64_t> keys;
    std::vector<float> priorities;
    // At least 200 rounds, and on until some update raced an eviction (the inserter may get
    // little CPU on a loaded machine).
    const auto deadline = std::chrono::steady_clock::now() + kDeadline;
    for (int round = 0; round < 200 || evicted.load() == 0; ++round) {
      if (std::chrono::steady_clock::now() > deadline) return false;
      if (table.Sample(Spec(64), &batch) != Status::kOk) return false;
      if (round % 2 == 0) {  // update this batch after the next one was drawn
        keys = batch.keys;
        continue;
      }
      priorities.clear();
      for (uint64_t k : keys) priorities.push_back(PriorityOf(k));
      const UpdateResult r = table.UpdatePriorities(keys, priorities);
      if (r.invalid != 0) return false;
      applied += r.applied;
      evicted += r.evicted;
    }
    return true;
  };
  auto l1 = std::async(std::launch::async, learner);
  auto l2 = std::async(std::launch::async, learner);
  // Checkpoints taken meanwhile must each be one consistent state.
  int checkpoints = 0;
  while (l1.wait_for(0ms) != std::future_status::ready ||
         l2.wait_for(0ms) != std::future_status::ready || checkpoints < 5) {
    ExpectConsistent(table.Checkpoint());
    const TableChanges c = table.Changes(/*full=*/false);
    EXPECT_EQ(c.head.weights.size(), c.head.storage.next_key - c.first_key);
    ++checkpoints;
    if (HasFatalFailure()) break;
  }
  const bool ok1 = l1.get(), ok2 = l2.get();
  stop = true;
  inserter.join();
  EXPECT_TRUE(ok1 && ok2);
  EXPECT_GT(applied.load(), 0u);
  EXPECT_GT(evicted.load(), 0u);
  const TableStats stats = table.Stats();
  EXPECT_EQ(stats.priority_updates, applied.load());
  EXPECT_EQ(stats.evicted_key_updates, evicted.load());
  ExpectConsistent(table.Checkpoint());
}

}  // namespace
}  // namespace apprentice::replay
