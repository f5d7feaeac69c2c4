// Backpressure over the real processes: a replay server whose rate limiter holds inserts back
// (nothing samples) must stop the actor within a short, bounded backlog — the chunk reader
// (replay.chunk_backlog), the server's take, the bulk domain's delivery queue and the actor's
// writer history (actor.publish_backlog) — not hundreds of chunks later. Otherwise the
// configured updates-per-env-step ratio does not hold while a learner pretrains or lags.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <thread>

#include "core/dds/node.h"
#include "core/dds/reader.h"
#include "tests/learner/cluster.h"

namespace apprentice::learner {
namespace {

using namespace std::chrono_literals;
using testing::Cluster;

constexpr int kChunk = 32;      // steps per chunk (Hopper: ~2.4 kB a chunk)
constexpr int kMinSize = 200;   // the limiter admits min_size + error_buffer / spi steps unsampled
constexpr int kSpi = 8;
constexpr int kErrorBuffer = 256;

TEST(Backpressure, ARateLimitedReplayServerStopsTheActorWithinTheBacklog) {
  Cluster c("backpressure",
            "task: {name: hopper}\nalgorithm: ddpg\n"
            "actor: {envs: 4, chunk_length: " + std::to_string(kChunk) +
            ", publish_timeout_s: 120, stats_period_s: 0.2}\n"
            "replay:\n  checkpoint: {path: \"\"}\n  tables:\n    prioritized: {enabled: false}\n"
            "    uniform: {enabled: true, capacity: 100000, min_size_to_sample: " +
            std::to_string(kMinSize) + ", samples_per_insert: " + std::to_string(kSpi) +
            ", error_buffer: " + std::to_string(kErrorBuffer) +
            ", max_chunk_steps: " + std::to_string(kChunk) + ", max_batch_size: 32, max_sequence_length: 2}\n");
  dds::Node node({0, c.run(), "test-observer"});
  dds::Reader<dds::ActorStats> actor_stats(node);
  dds::Reader<dds::ReplayStats> replay_stats(node);
  c.Start("replay", APPRENTICE_REPLAY_BIN, {});
  c.Start("actor-0", APPRENTICE_ACTOR_BIN, {});

  // Run until the actor's step count stops growing (it is blocked) or 40 s pass.
  uint64_t actor_steps = 0, replay_size = 0, last_growth_steps = 0;
  auto last_growth = std::chrono::steady_clock::now();
  const auto deadline = last_growth + 40s;
  while (std::chrono::steady_clock::now() < deadline) {
    actor_stats.Wait(200ms);
    actor_stats.Take([&](const dds::ActorStats& s) {
      if (!s.evaluation) actor_steps = std::max<uint64_t>(actor_steps, s.env_steps);
    });
    replay_stats.Take([&](const dds::ReplayStats& s) { replay_size = s.size; });
    if (actor_steps > last_growth_steps) {
      last_growth_steps = actor_steps;
      last_growth = std::chrono::steady_clock::now();
    } else if (actor_steps > 0 && replay_size + kChunk >= kMinSize + kErrorBuffer / kSpi &&
               std::chrono::steady_clock::now() - last_growth > 4s) {
      break;  // blocked by flow control (and the table holds what the limiter admits)
    }
  }
  ASSERT_GT(actor_steps, 0u) << c.Logs();
  const uint64_t admitted = kMinSize + kErrorBuffer / kSpi;
  EXPECT_LE(replay_size, admitted + kChunk) << "the rate limiter let more in than it should";
  EXPECT_GE(replay_size, admitted - kChunk) << c.Logs();
  // At most 32 (reader) + 8 (take) + 16 (delivery queue) chunks + 128 kB of unacknowledged
  // writes; measured 57 chunks. With Cyclone's defaults for the bulk domain (a 256-sample
  // delivery queue, 500 kB; APPRENTICE_BULK_DDS_CONFIG="") it measured 185.
  const uint64_t backlog_steps = actor_steps - std::min(actor_steps, replay_size);
  EXPECT_LE(backlog_steps, uint64_t{120 * kChunk})
      << "actor " << actor_steps << " env steps, replay " << replay_size << "\n" << c.Logs();
  std::cout << "actor " << actor_steps << " env steps, replay holds " << replay_size
            << ", backlog " << backlog_steps << " steps (" << backlog_steps / kChunk << " chunks)\n";
}

}  // namespace
}  // namespace apprentice::learner
