// End to end inside one process: a fake actor and a fake learner talk to the replay service over
// loopback DDS (a run id of their own, so concurrent tests never meet).
#include "replay_server/replay_service.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <optional>
#include <thread>

#include "core/common/error.h"
#include "core/dds/reader.h"
#include "core/dds/sequence.h"
#include "core/dds/writer.h"
#include "tests/replay/test_util.h"

namespace apprentice::replay {
namespace {

using namespace std::chrono_literals;

std::string RunId() {
  return "replay-svc-" + std::to_string(::getpid()) + "-" +
         std::to_string(std::chrono::steady_clock::now().time_since_epoch().count() % 1000000);
}

struct Reply {
  apprentice_msg_SampleStatus status;
  uint32_t batch_size;
  std::vector<uint64_t> keys;
  std::vector<uint32_t> lengths;
  std::string message;
};

class ReplayServiceTest : public ::testing::Test {
 protected:
  ReplayServiceTest()
      : run_(RunId()),
        server_node_({0, run_, "replay-0"}),
        actor_node_({0, run_, "actor-0"}),
        learner_node_({0, run_, "learner-0"}) {}

  ReplayServiceConfig Config() {
    ReplayServiceConfig c;
    c.obs_dim = 2;
    c.act_dim = 1;
    TableOptions t;
    t.obs_dim = 2;
    t.act_dim = 1;
    t.capacity = 1000;
    t.max_chunk_steps = 50;
    t.max_batch_size = 64;
    t.max_sequence_length = 11;
    t.rate_limiter.min_size_to_sample = 10;
    c.tables.push_back(t);
    c.max_request_wait = std::chrono::seconds(10);  // a loaded machine may take a while to store
    return c;
  }

  std::optional<Reply> Request(dds::Writer<dds::SampleRequest>& w, dds::Reader<dds::SampleReply>& r,
                               uint64_t id, uint32_t batch, uint32_t timeout_ms,
                               const char* table = "prioritized") {
    dds::SampleRequest req{};
    req.request_id = id;
    dds::SetString(req.table, table);
    req.batch_size = batch;
    req.sequence_length = 4;
    req.timeout_ms = timeout_ms;
    w.Write(req);
    const auto deadline =
        std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms) + 10s;
    std::optional<Reply> got;
    while (!got && std::chrono::steady_clock::now() < deadline) {
      if (!r.Wait(200ms)) continue;
      r.Take([&](const dds::SampleReply& s) {
        if (s.request_id != id) return;
        Reply rep;
        rep.status = s.status;
        rep.batch_size = s.batch_size;
        auto k = dds::View(s.keys);
        rep.keys.assign(k.begin(), k.end());
        auto l = dds::View(s.lengths);
        rep.lengths.assign(l.begin(), l.end());
        rep.message = std::string(dds::GetString(s.message));
        got = rep;
      });
    }
    return got;
  }

  std::string run_;
  dds::Node server_node_, actor_node_, learner_node_;
};

TEST_F(ReplayServiceTest, ActorToLearnerRoundTrip) {
  ReplayService service(server_node_, Config());
  service.Start();
  dds::Writer<dds::TrajectoryChunk> actor(actor_node_);
  dds::Writer<dds::SampleRequest> requests(learner_node_);
  dds::Reader<dds::SampleReply> replies(learner_node_);
  dds::Writer<dds::PriorityUpdate> updates(learner_node_);
  ASSERT_TRUE(actor.WaitForReaders(1, 5s));
  ASSERT_TRUE(requests.WaitForReaders(1, 5s));
  ASSERT_TRUE(updates.WaitForReaders(1, 5s));

  // Empty table: an answer "not ready", not silence.
  auto r = Request(requests, replies, 1, 8, 50);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->status, apprentice_msg_SAMPLE_NOT_READY);
  // Unknown table: bad request.
  r = Request(requests, replies, 2, 8, 50, "nope");
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->status, apprentice_msg_SAMPLE_BAD_REQUEST);

  auto owned = testing::MakeChunk(2, 1, 20, 0, true, {{9, step_flags::kTerminated}});
  owned.sender = "actor-0";
  auto bad = testing::MakeChunk(2, 1, 5, 0);
  bad.flags[2] = 2;  // an end not listed in boundary_steps
  for (auto* c : {&owned, &bad}) {
    dds::TrajectoryChunk msg{};
    msg.obs_dim = 2;
    msg.act_dim = 1;
    msg.num_steps = c->num_steps();
    msg.episode_id = 1;
    msg.policy_version = 3;
    dds::Borrow(msg.observations, c->observations);
    dds::Borrow(msg.actions, c->actions);
    dds::Borrow(msg.rewards, c->rewards);
    dds::Borrow(msg.dense_rewards, c->dense_rewards);
    dds::Borrow(msg.step_flags, c->flags);
    dds::Borrow(msg.boundary_steps, c->boundary_steps);
    dds::Borrow(msg.boundary_next_observations, c->boundary_next_observations);
    ASSERT_EQ(actor.Write(msg), dds::WriteResult::kOk);
  }
  // The sample waits (inside its timeout) until the chunk is stored.
  r = Request(requests, replies, 3, 16, 10000);
  ASSERT_TRUE(r.has_value());
  ASSERT_EQ(r->status, apprentice_msg_SAMPLE_OK) << r->message;
  ASSERT_EQ(r->batch_size, 16u);
  for (size_t i = 0; i < 16; ++i) {
    ASSERT_LT(r->keys[i], 20u);
    EXPECT_EQ(r->lengths[i], std::min<uint32_t>(3, (r->keys[i] <= 9 ? 10 : 20) - r->keys[i]));
  }
  dds::PriorityUpdate up{};
  dds::SetString(up.table, "prioritized");
  std::vector<uint64_t> keys = {r->keys[0], 5000};
  std::vector<float> prios = {7.0f, 1.0f};
  dds::Borrow(up.keys, keys);
  dds::Borrow(up.priorities, prios);
  updates.Write(up);
  const auto deadline = std::chrono::steady_clock::now() + 5s;
  // The malformed chunk may be taken after the good one answered the sample (another take on a
  // loaded machine), so wait for its rejection too instead of assuming it came first.
  while (std::chrono::steady_clock::now() < deadline &&
         (service.table("prioritized")->Stats().invalid_priority_updates == 0 ||
          service.dds_rejects().Total() == 0)) {
    std::this_thread::sleep_for(20ms);
  }
  const TableStats s = service.table("prioritized")->Stats();
  EXPECT_EQ(s.priority_updates, 1u);
  EXPECT_EQ(s.invalid_priority_updates, 1u);  // key 5000 was never issued
  EXPECT_DOUBLE_EQ(s.priority_max, 7.0);
  EXPECT_EQ(s.size, 20u);
  EXPECT_EQ(service.dds_rejects().Total(), 1u);  // the malformed chunk, rejected at the edge
  service.Stop();
  // After Stop a pending request cannot be answered: the service is gone. Checkpoint still works.
  EXPECT_GE(service.replies_sent(), 3u);
}

// Requests are served in parallel: one that waits for a table that is not ready yet does not
// hold back another on a ready table, while an actor keeps inserting.
TEST_F(ReplayServiceTest, AWaitingRequestDoesNotHoldBackAnotherWhileInsertsRun) {
  ReplayServiceConfig config = Config();
  TableOptions waiting = config.tables[0];
  waiting.name = "uniform";
  waiting.selector = "uniform";
  waiting.capacity = 1'000'000;
  waiting.rate_limiter.min_size_to_sample = 1'000'000;  // never ready in this test
  config.tables.push_back(waiting);
  ReplayService service(server_node_, config);
  service.Start();
  dds::Writer<dds::TrajectoryChunk> actor(actor_node_);
  dds::Writer<dds::SampleRequest> requests(learner_node_);
  dds::Reader<dds::SampleReply> replies(learner_node_);
  ASSERT_TRUE(actor.WaitForReaders(1, 5s));
  ASSERT_TRUE(requests.WaitForReaders(1, 5s));

  std::atomic<bool> stop{false};
  std::thread inserts([&] {
    auto owned = testing::MakeChunk(2, 1, 20, 0);
    dds::TrajectoryChunk msg{};
    msg.obs_dim = 2;
    msg.act_dim = 1;
    msg.num_steps = owned.num_steps();
    dds::Borrow(msg.observations, owned.observations);
    dds::Borrow(msg.actions, owned.actions);
    dds::Borrow(msg.rewards, owned.rewards);
    dds::Borrow(msg.dense_rewards, owned.dense_rewards);
    dds::Borrow(msg.step_flags, owned.flags);
    dds::Borrow(msg.boundary_steps, owned.boundary_steps);
    dds::Borrow(msg.boundary_next_observations, owned.boundary_next_observations);
    for (uint64_t episode = 1; !stop; ++episode) {
      msg.episode_id = episode;
      actor.Write(msg);
    }
  });
  Table* ready = service.table("prioritized");
  const auto filled = std::chrono::steady_clock::now() + 20s;
  while (ready->Stats().size < 10 && std::chrono::steady_clock::now() < filled) {
    std::this_thread::sleep_for(10ms);
  }
  auto send = [&](uint64_t id, const char* table, uint32_t timeout_ms) {
    dds::SampleRequest req{};
    req.request_id = id;
    dds::SetString(req.table, table);
    req.batch_size = 8;
    req.sequence_length = 4;
    req.timeout_ms = timeout_ms;
    requests.Write(req);
  };
  const uint64_t inserted_before = ready->Stats().total_inserts;
  send(1, "uniform", 5000);  // waits its whole timeout, then NOT_READY
  send(2, "prioritized", 5000);
  send(3, "prioritized", 5000);
  std::vector<std::pair<uint64_t, apprentice_msg_SampleStatus>> order;
  const auto deadline = std::chrono::steady_clock::now() + 30s;
  while (order.size() < 3 && std::chrono::steady_clock::now() < deadline) {
    if (!replies.Wait(200ms)) continue;
    replies.Take([&](const dds::SampleReply& r) { order.emplace_back(r.request_id, r.status); });
  }
  stop = true;
  inserts.join();
  service.Stop();
  ASSERT_EQ(order.size(), 3u);
  // Both ready requests were answered before the waiting one timed out.
  EXPECT_EQ(order[0].second, apprentice_msg_SAMPLE_OK);
  EXPECT_EQ(order[1].second, apprentice_msg_SAMPLE_OK);
  EXPECT_NE(order[0].first, 1u);
  EXPECT_NE(order[1].first, 1u);
  EXPECT_EQ(order[2].first, 1u);
  EXPECT_EQ(order[2].second, apprentice_msg_SAMPLE_NOT_READY);
  EXPECT_GT(ready->Stats().total_inserts, inserted_before);  // inserts went on meanwhile
}

// The shared config schema (configs/README.md): task.name is enough.
TEST(ReplayServiceConfigTest, DefaultsFromTheSharedSchema) {
  Config c = Config::FromString("run: {name: r1}\ntask: {name: hopper}\ndemos: {path: d.h5}\n",
                                "test.yaml");
  ReplayServiceConfig r = ReplayServiceConfigFrom(c);
  EXPECT_EQ(r.obs_dim, 11u);
  EXPECT_EQ(r.act_dim, 3u);
  EXPECT_EQ(r.task, "hopper");
  EXPECT_EQ(r.demos_path, "d.h5");
  EXPECT_EQ(r.demo_episodes, 0);  // all of the file
  EXPECT_EQ(r.checkpoint_path, "runs/r1/checkpoints/replay.ckpt");
  ASSERT_EQ(r.tables.size(), 1u);
  EXPECT_EQ(r.tables[0].obs_dim, 11u);
  EXPECT_EQ(r.tables[0].act_dim, 3u);

  c.ApplyOverride("run.dir=/tmp/x");
  c.ApplyOverride("replay.demos=other.h5");
  c.ApplyOverride("task.name=walker2d");
  r = ReplayServiceConfigFrom(c);
  EXPECT_EQ(r.obs_dim, 17u);
  EXPECT_EQ(r.act_dim, 6u);
  EXPECT_EQ(r.demos_path, "other.h5");
  EXPECT_EQ(r.checkpoint_path, "/tmp/x/checkpoints/replay.ckpt");
  // The run's demos.episodes (a study of 1, 5 or 20 demonstrations from one file) reaches the
  // replay server; replay.demo_episodes overrides it.
  c.ApplyOverride("demos.episodes=5");
  EXPECT_EQ(ReplayServiceConfigFrom(c).demo_episodes, 5);
  c.ApplyOverride("replay.demo_episodes=1");
  EXPECT_EQ(ReplayServiceConfigFrom(c).demo_episodes, 1);
  c.ApplyOverride("replay.checkpoint.path=\"\"");
  EXPECT_EQ(ReplayServiceConfigFrom(c).checkpoint_path, "");
  c.ApplyOverride("replay.checkpoint.path=a/b.ckpt");
  EXPECT_EQ(ReplayServiceConfigFrom(c).checkpoint_path, "a/b.ckpt");
}

TEST(ReplayServiceConfigTest, ExplicitDimsWithoutTaskAndMismatchIsAnError) {
  Config c = Config::FromString("replay: {obs_dim: 2, act_dim: 1}\n", "test.yaml");
  ReplayServiceConfig r = ReplayServiceConfigFrom(c);
  EXPECT_EQ(r.obs_dim, 2u);
  EXPECT_EQ(r.demos_path, "");
  EXPECT_EQ(r.checkpoint_path, "");  // no run.name, no run.dir: no checkpoints
  EXPECT_THROW(ReplayServiceConfigFrom(Config::FromString("replay: {}\n", "t.yaml")), Error);
  Config bad = Config::FromString("task: {name: hopper}\nreplay: {obs_dim: 12}\n", "t.yaml");
  try {
    ReplayServiceConfigFrom(bad);
    FAIL() << "mismatch accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kConfig);
    EXPECT_NE(std::string(e.what()).find("replay.obs_dim"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace apprentice::replay
