// The collector's env_steps sum never goes backwards when an actor restarts: the last count of a
// finished incarnation is kept and the new incarnation's count added to it.
#include "tools/stats_collector.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <thread>

#include "core/dds/node.h"
#include "core/dds/writer.h"
#include "tests/common/subprocess.h"

namespace apprentice::tools {
namespace {

using namespace std::chrono_literals;

TEST(RestartSafeCountsTest, KeepsTheLastCountOfAFinishedIncarnation) {
  RestartSafeCounts c;
  c.Update("actor-0", 100, 500);
  c.Update("actor-0", 100, 25372);
  EXPECT_EQ(c.Total("actor-0"), 25372u);
  c.Update("actor-0", 200, 10);  // restarted: counts from 0 again
  EXPECT_EQ(c.Total("actor-0"), 25382u);
  c.Update("actor-0", 100, 25400);  // a late sample of the finished incarnation: ignored
  EXPECT_EQ(c.Total("actor-0"), 25382u);
  c.Update("actor-0", 200, 14264);
  EXPECT_EQ(c.Total("actor-0"), 25372u + 14264u);
  c.Update("actor-0", 200, 14000);  // reordered within an incarnation: no step back either
  EXPECT_EQ(c.Total("actor-0"), 25372u + 14264u);
  c.Update("actor-1", 150, 7);
  EXPECT_EQ(c.Total("actor-1"), 7u);
  EXPECT_EQ(c.Total("actor-0"), 25372u + 14264u);
  EXPECT_EQ(c.Total("actor-9"), 0u);
}

TEST(RestartSafeCountsTest, ASenderThatReportsTotalsReplacesInsteadOfAdding) {
  RestartSafeCounts c;
  c.Update("actor-0", 100, 25372);
  // Restarted with --counters --resume: it goes on from its own earlier count.
  c.Update("actor-0", 200, 25400, /*total=*/true);
  EXPECT_EQ(c.Total("actor-0"), 25400u);
  c.Update("actor-0", 200, 26000, true);
  EXPECT_EQ(c.Total("actor-0"), 26000u);
  c.Update("actor-0", 300, 100);  // restarted without them: counts from 0, added again
  EXPECT_EQ(c.Total("actor-0"), 26100u);
}

TEST(StepAccountingTest, WarnsOnlyBeyondWhatTransitExplains) {
  MonitorRow r;
  r.actor_steps_acked = 100000;
  r.env_steps_per_s = 5000;
  EXPECT_FALSE(UnaccountedBeyondTransit(r));  // no replay inserts: an on-policy run
  r.replay_inserts = 90000;
  r.replay_rejected_steps = 400;
  r.replay_lost = 1000;
  EXPECT_EQ(UnaccountedSteps(r), 8600);
  EXPECT_FALSE(UnaccountedBeyondTransit(r));  // under 20k: in transit
  r.replay_inserts = 60000;
  EXPECT_EQ(UnaccountedSteps(r), 38600);
  EXPECT_TRUE(UnaccountedBeyondTransit(r));
  r.env_steps_per_s = 20000;  // 3 s of output is 60k steps: still transit
  EXPECT_FALSE(UnaccountedBeyondTransit(r));
}

TEST(WindowRateTest, ASteadyRateFromBurstyReadings) {
  WindowRate rate(10.0);
  EXPECT_LT(rate.Add(0.0, 0), 0);    // one reading: no rate yet
  EXPECT_LT(rate.Add(0.5, 400), 0);  // under 1 s: too little to say
  // A rate-limited run: 400 steps in every third 1-s interval, none in the others.
  uint64_t count = 400;
  double last = -1;
  for (int i = 1; i <= 30; ++i) {
    if (i % 3 == 0) count += 400;
    last = rate.Add(static_cast<double>(i), count);
    ASSERT_GE(last, 0) << "at " << i << " s";
  }
  // Over the last 10 s (20..30): 3 or 4 bursts, never 0 and never 400.
  EXPECT_GT(last, 100.0);
  EXPECT_LT(last, 170.0);
  // The window forgets: the counter stops, and after 10 s the rate is 0.
  for (int i = 31; i <= 41; ++i) last = rate.Add(static_cast<double>(i), count);
  EXPECT_DOUBLE_EQ(last, 0.0);
}

// Waits until the collector's row satisfies pred (the samples travel over DDS).
template <typename Pred>
MonitorRow PollUntil(StatsCollector& collector, Pred pred) {
  MonitorRow row;
  for (int i = 0; i < 200; ++i) {
    collector.Poll();
    row = collector.Row(0);
    if (pred(row)) break;
    std::this_thread::sleep_for(50ms);
  }
  return row;
}

TEST(StatsCollectorTest, TwoIncarnationsOfOneActor) {
  const std::string run = apprentice::testing::UniqueRunId("collector");
  dds::Node monitor({0, run, "monitor-0"});
  StatsCollector collector(monitor);
  {
    dds::Node first({0, run, "actor-0"});
    dds::Writer<dds::ActorStats> writer(first);
    ASSERT_TRUE(writer.WaitForReaders(1, 10s));
    dds::ActorStats s{};
    s.env_steps = 25372;
    writer.Write(s);
    const MonitorRow row =
        PollUntil(collector, [](const MonitorRow& r) { return r.env_steps > 0; });
    EXPECT_EQ(row.env_steps, 25372u);
  }
  std::this_thread::sleep_for(2ms);  // the incarnation is the node's start time in ns
  dds::Node second({0, run, "actor-0"});
  ASSERT_GT(second.incarnation(), 0u);
  dds::Writer<dds::ActorStats> writer(second);
  ASSERT_TRUE(writer.WaitForReaders(1, 10s));
  dds::ActorStats s{};
  s.env_steps = 14264;
  writer.Write(s);
  const MonitorRow row =
      PollUntil(collector, [](const MonitorRow& r) { return r.env_steps != 25372u; });
  EXPECT_EQ(row.env_steps, 25372u + 14264u);
  EXPECT_EQ(row.actors, 1);
}

// A resumed actor (or any actor, for a monitor that starts late) arrives with its whole count:
// env steps/s shows its rate, not that count over the last few seconds.
TEST(StatsCollectorTest, AnActorArrivingWithItsCountIsNoBurstOfSteps) {
  const std::string run = apprentice::testing::UniqueRunId("collector-rate");
  dds::Node monitor({0, run, "monitor-0"});
  StatsCollector collector(monitor);
  double t = 0;
  for (; t < 3; t += 1) collector.Row(t);  // no actor yet: 0 steps
  dds::Node actor({0, run, "actor-0"});
  dds::Writer<dds::ActorStats> writer(actor);
  ASSERT_TRUE(writer.WaitForReaders(1, 10s));
  dds::ActorStats s{};
  s.env_steps = 1000000;
  s.env_steps_per_s = 100;
  writer.Write(s);
  MonitorRow row;
  for (int i = 0; i < 200 && row.env_steps == 0; ++i) {
    collector.Poll();
    row = collector.Row(t);
    std::this_thread::sleep_for(50ms);
  }
  ASSERT_EQ(row.env_steps, 1000000u);
  EXPECT_DOUBLE_EQ(row.env_steps_per_s, 100.0);  // the actor's own rate until the window spans 1 s
  for (int k = 1; k <= 3; ++k) {
    s.env_steps = 1000000 + 100 * k;
    writer.Write(s);
    for (int i = 0; i < 200 && row.env_steps != s.env_steps; ++i) {
      collector.Poll();
      row = collector.Row(t + k);
      std::this_thread::sleep_for(20ms);
    }
    ASSERT_EQ(row.env_steps, s.env_steps);
    EXPECT_NEAR(row.env_steps_per_s, 100.0, 1e-6) << "after " << k << " s";
  }
}

TEST(StatsCollectorTest, ReplayInsertsColumn) {
  const std::string run = apprentice::testing::UniqueRunId("collector_replay");
  dds::Node monitor({0, run, "monitor-0"});
  StatsCollector collector(monitor);
  dds::Node replay({0, run, "replay-0"});
  dds::Writer<dds::ReplayStats> writer(replay);
  ASSERT_TRUE(writer.WaitForReaders(1, 10s));
  dds::ReplayStats s{};
  s.total_inserts = 1234;
  writer.Write(s);
  const MonitorRow row =
      PollUntil(collector, [](const MonitorRow& r) { return r.replay_inserts > 0; });
  EXPECT_EQ(row.replay_inserts, 1234u);
  const auto cols = RowColumns();
  const auto values = RowValues(row);
  ASSERT_EQ(cols.size(), values.size());
  const auto it = std::find(cols.begin(), cols.end(), "replay_inserts");
  ASSERT_NE(it, cols.end());
  EXPECT_DOUBLE_EQ(values[static_cast<size_t>(it - cols.begin())], 1234.0);
}

}  // namespace
}  // namespace apprentice::tools
