#include "replay_server/step_storage.h"

#include <gtest/gtest.h>

#include <vector>

#include "core/common/error.h"
#include "tests/replay/test_util.h"

namespace apprentice::replay {
namespace {

using testing::MakeChunk;
using testing::MakeDemos;

StorageLayout Layout(size_t capacity, size_t demo_capacity = 0, bool link = true) {
  StorageLayout l;
  l.obs_dim = 2;
  l.act_dim = 1;
  l.capacity = capacity;
  l.demo_capacity = demo_capacity;
  l.link_chunks = link;
  return l;
}

struct Seq {
  explicit Seq(size_t n)
      : obs((n + 1) * 2, -1.0f), act(n, -1.0f), rew(n, -1.0f), dense(n, -1.0f), flags(n, 0xff) {}
  SequenceOut out() {
    return {obs.data(), act.data(), rew.data(), dense.data(), nullptr, flags.data()};
  }
  std::vector<float> obs, act, rew, dense;
  std::vector<uint8_t> flags;
};

TEST(StepStorageTest, FullSequenceInsideAChunk) {
  StepStorage s(Layout(100));
  const AppendResult r = s.Append(MakeChunk(2, 1, 20, 0).view());
  EXPECT_EQ(r.first_key, 0u);
  EXPECT_EQ(r.count, 20u);
  Seq q(5);
  EXPECT_EQ(s.ReadSequence(3, 5, q.out()), 5u);
  for (int k = 0; k <= 5; ++k) EXPECT_EQ(q.obs[2 * k], 3.0f + k) << k;  // rows 3..8
  for (int k = 0; k < 5; ++k) {
    EXPECT_EQ(q.act[k], 3.5f + k);
    EXPECT_EQ(q.rew[k], 3.0f + k);
    EXPECT_EQ(q.dense[k], -3.0f - k);
    EXPECT_EQ(q.flags[k], 0);
  }
}

TEST(StepStorageTest, SequenceStopsAtTerminationWithFinalObservation) {
  StepStorage s(Layout(100));
  // Steps 0..9; step 4 terminates; step 5 starts a new episode.
  s.Append(MakeChunk(2, 1, 10, 0, true, {{4, step_flags::kTerminated}}).view());
  Seq q(5);
  EXPECT_EQ(s.ReadSequence(2, 5, q.out()), 3u);  // steps 2, 3, 4
  EXPECT_EQ(q.flags[2], step_flags::kTerminated);
  EXPECT_EQ(q.obs[2 * 3], 5.0f);   // final observation of step 4 (boundary record: g + 1)
  EXPECT_EQ(q.obs[2 * 4], -1.0f);  // untouched past the length
  EXPECT_EQ(q.rew[3], -1.0f);
  // The new episode starts at key 5 with kFirst.
  Seq q2(3);
  EXPECT_EQ(s.ReadSequence(5, 3, q2.out()), 3u);
  EXPECT_EQ(q2.flags[0], step_flags::kFirst);
}

TEST(StepStorageTest, TruncationIsKeptApartFromTermination) {
  StepStorage s(Layout(100));
  s.Append(MakeChunk(2, 1, 10, 0, true, {{6, step_flags::kTruncated}}).view());
  Seq q(10);
  EXPECT_EQ(s.ReadSequence(4, 10, q.out()), 3u);  // 4, 5, 6
  EXPECT_EQ(q.flags[2], step_flags::kTruncated);
  EXPECT_FALSE(q.flags[2] & step_flags::kTerminated);
  EXPECT_EQ(q.obs[2 * 3], 7.0f);  // bootstrap observation
}

TEST(StepStorageTest, LinkedChunksFormOneEpisode) {
  StepStorage s(Layout(100));
  auto a = MakeChunk(2, 1, 5, 0);         // steps 0..4, last boundary next obs = 5
  auto b = MakeChunk(2, 1, 5, 5, false);  // continues: first obs 5
  a.episode_id = b.episode_id = 7;
  // Another environment's chunk in between must not break the link.
  auto other = MakeChunk(2, 1, 3, 100);
  other.env_index = 1;
  s.Append(a.view());
  s.Append(other.view());
  const AppendResult r = s.Append(b.view());
  EXPECT_TRUE(r.linked);
  EXPECT_EQ(r.first_key, 8u);
  Seq q(6);
  EXPECT_EQ(s.ReadSequence(2, 6, q.out()), 6u);  // 2, 3, 4 | 5, 6, 7
  for (int k = 0; k <= 6; ++k) EXPECT_EQ(q.obs[2 * k], 2.0f + k) << k;
  EXPECT_EQ(q.rew[5], 7.0f);
}

// A chunk that holds an episode end carries the episode id of its first step; the actor counts
// one episode per end, so the next chunk (id + 1) continues the chunk's last episode.
TEST(StepStorageTest, LinksAfterAnEpisodeEndInsideTheChunk) {
  StepStorage s(Layout(100));
  auto a = MakeChunk(2, 1, 8, 0, true, {{2, step_flags::kTerminated}});  // episodes 7 | 8
  auto b = MakeChunk(2, 1, 5, 8, false);
  a.episode_id = 7;
  b.episode_id = 8;
  s.Append(a.view());
  EXPECT_TRUE(s.Append(b.view()).linked);
  Seq q(6);
  EXPECT_EQ(s.ReadSequence(4, 6, q.out()), 6u);  // 4 .. 7 | 8, 9
  EXPECT_EQ(q.obs[2 * 6], 10.0f);
  auto stale = MakeChunk(2, 1, 5, 13, false);
  stale.episode_id = 7;  // the episode that already ended
  EXPECT_FALSE(s.Append(stale.view()).linked);
}

TEST(StepStorageTest, ChunksAreNotLinkedAcrossEpisodesOrMismatches) {
  StepStorage s(Layout(100));
  auto a = MakeChunk(2, 1, 5, 0);
  auto b = MakeChunk(2, 1, 5, 5, false);
  b.episode_id = 1;  // another episode id
  s.Append(a.view());
  EXPECT_FALSE(s.Append(b.view()).linked);
  auto c = MakeChunk(2, 1, 5, 50, false);  // same episode, but obs do not continue
  c.episode_id = 1;
  EXPECT_FALSE(s.Append(c.view()).linked);
  auto d = MakeChunk(2, 1, 5, 55, true);  // kFirst: a new episode
  d.episode_id = 1;
  EXPECT_FALSE(s.Append(d.view()).linked);
  // Sequence at the newest data stops at the chunk end, bootstrapping from its next obs.
  Seq q(10);
  EXPECT_EQ(s.ReadSequence(s.next_key() - 2, 10, q.out()), 2u);
  EXPECT_EQ(q.flags[1], 0);
  EXPECT_EQ(q.obs[2 * 2], 60.0f);
}

TEST(StepStorageTest, FifoEvictionAndKeyMapping) {
  StepStorage s(Layout(10));
  for (int c = 0; c < 5; ++c) s.Append(MakeChunk(2, 1, 4, 10.0f * c).view());
  EXPECT_EQ(s.agent_size(), 10u);
  EXPECT_EQ(s.oldest_key(), 10u);
  EXPECT_EQ(s.next_key(), 20u);
  EXPECT_FALSE(s.Contains(9));
  EXPECT_TRUE(s.Contains(10));
  for (uint64_t k = 10; k < 20; ++k) {
    EXPECT_EQ(s.KeyOfSlot(s.SlotOf(k)), k);
    // key 10 is chunk 2 step 2 => 22
    EXPECT_EQ(s.observation(k)[0], 10.0f * (k / 4) + k % 4);
  }
  Seq q(3);
  EXPECT_EQ(s.ReadSequence(10, 3, q.out()), 2u);  // 22, 23 (chunk end, not linked: new episodes)
  EXPECT_EQ(q.obs[2 * 2], 24.0f);
}

TEST(StepStorageTest, DemosAreNeverEvicted) {
  StepStorage s(Layout(8, 6));
  s.LoadDemos(MakeDemos(2, 1, 2, 3, /*terminated=*/false));  // rows 0..5, episodes 0-2, 3-5
  EXPECT_EQ(s.demo_count(), 6u);
  for (int c = 0; c < 10; ++c) s.Append(MakeChunk(2, 1, 4, 10.0f * c).view());
  EXPECT_EQ(s.size(), 6u + 8u);
  for (uint64_t k = 0; k < 6; ++k) {
    ASSERT_TRUE(s.Contains(k));
    EXPECT_TRUE(s.flags(k) & step_flags::kDemo);
    EXPECT_EQ(s.observation(k)[0], 1000.0f + k);
  }
  Seq q(5);
  EXPECT_EQ(s.ReadSequence(1, 5, q.out()), 2u);  // rows 1, 2 (timeout at 2)
  EXPECT_EQ(q.flags[1], step_flags::kTruncated);
  EXPECT_EQ(q.obs[2 * 2], 1003.0f);  // next_observations[2]
  EXPECT_EQ(q.flags[0], 0);
  EXPECT_THROW(s.LoadDemos(MakeDemos(2, 1, 1, 2)), Error);
}

TEST(StepStorageTest, SnapshotRestoreRoundTrip) {
  StepStorage s(Layout(12, 4));
  s.LoadDemos(MakeDemos(2, 1, 1, 4));
  auto a = MakeChunk(2, 1, 5, 0);
  auto b = MakeChunk(2, 1, 5, 5, false);
  for (int i = 0; i < 3; ++i) s.Append(MakeChunk(2, 1, 3, 100.0f + 10 * i).view());
  s.Append(a.view());
  s.Append(b.view());
  const StorageSnapshot snap = s.Snapshot();
  StepStorage r(Layout(12, 4));
  r.Restore(snap);
  EXPECT_EQ(r.oldest_key(), s.oldest_key());
  EXPECT_EQ(r.next_key(), s.next_key());
  for (uint64_t k = 0; k < s.next_key(); ++k) {
    ASSERT_EQ(r.Contains(k), s.Contains(k));
    if (!s.Contains(k)) continue;
    Seq x(4), y(4);
    ASSERT_EQ(r.ReadSequence(k, 4, x.out()), s.ReadSequence(k, 4, y.out())) << k;
    EXPECT_EQ(x.obs, y.obs);
    EXPECT_EQ(x.flags, y.flags);
  }
  // The restored stream state still links the next chunk.
  auto c = MakeChunk(2, 1, 2, 10, false);
  EXPECT_TRUE(r.Append(c.view()).linked);
  // Inconsistent snapshots are reported, not loaded.
  StorageSnapshot bad = snap;
  bad.rewards.pop_back();
  EXPECT_THROW(r.Restore(bad), Error);
  bad = snap;
  bad.boundary_owner.pop_back();
  bad.boundary_successor.pop_back();
  bad.boundary_next_obs.resize(bad.boundary_next_obs.size() - 2);
  EXPECT_THROW(r.Restore(bad), Error);
}

}  // namespace
}  // namespace apprentice::replay
