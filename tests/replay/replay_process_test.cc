// End to end across processes over loopback DDS: apprentice-replay-server, a fake actor process
// (replay_fake_actor) and a fake learner process (replay_fake_learner), each in a run of its own.
// The server's config names only task.name (hopper: dims 11/3 come from the registry). This test
// process watches the server's ReplayStats topic and starts, signals and waits for the others.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <optional>
#include <sstream>
#include <string>

#include "core/dds/node.h"
#include "core/dds/reader.h"
#include "core/dds/sequence.h"
#include "core/demos/writer.h"
#include "tests/common/subprocess.h"
#include "tests/replay/test_util.h"

namespace apprentice::replay {
namespace {

using namespace std::chrono_literals;
using apprentice::testing::ChildProcess;
using apprentice::testing::UniqueRunId;
namespace fs = std::filesystem;

struct Stats {
  uint64_t size = 0, demo_count = 0, total_inserts = 0;
  double priority_max = 0;
  std::map<std::string, double> rejects;
  double Reject(const std::string& name) const {
    auto it = rejects.find(name);
    return it == rejects.end() ? -1 : it->second;
  }
  double DdsRejectTotal() const {
    double t = 0;
    for (const auto& [k, v] : rejects)
      if (k.rfind("dds.", 0) == 0) t += v;
    return t;
  }
};

std::string ReadText(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::map<std::string, std::string> ReadResult(const fs::path& p) {
  std::map<std::string, std::string> r;
  std::ifstream in(p);
  std::string line;
  while (std::getline(in, line)) {
    const auto eq = line.find('=');
    if (eq != std::string::npos) r[line.substr(0, eq)] = line.substr(eq + 1);
  }
  return r;
}

class ReplayProcessTest : public ::testing::Test {
 protected:
  ReplayProcessTest()
      : run_(UniqueRunId("replay-proc")),
        dir_(fs::temp_directory_path() / run_),
        node_({0, run_, "test"}),
        stats_(node_) {
    fs::create_directories(dir_);
  }
  ~ReplayProcessTest() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }

  fs::path WriteConfig(const std::string& replay_extra, bool with_demos, int demo_episodes = 0) {
    const fs::path p = dir_ / "config.yaml";
    std::ofstream out(p);
    out << "run: {name: " << run_ << ", dir: " << (dir_ / "run").string() << "}\n"
        << "task: {name: hopper}\n"
        << "dds: {learner_id: learner-0}\n";  // replay_fake_learner's id
    if (with_demos)
      out << "demos: {path: " << (dir_ / "demos.h5").string() << ", episodes: " << demo_episodes
          << "}\n";
    out << "replay:\n"
        << "  checkpoint: {every_s: 0}\n"
        << "  tables:\n"
        << "    prioritized: {capacity: 10000, alpha: 0.6, max_chunk_steps: 128, " << replay_extra
        << "}\n";
    return p;
  }

  fs::path CheckpointPath() const { return dir_ / "run" / "checkpoints" / "replay.ckpt"; }

  std::unique_ptr<ChildProcess> StartServer(const fs::path& config, bool resume,
                                            const std::string& log_name) {
    std::string cmd = std::string("exec '") + APPRENTICE_REPLAY_SERVER + "' --config '" +
                      config.string() + "' --id replay-0" + (resume ? " --resume" : "") + " >'" +
                      (dir_ / log_name).string() + "' 2>&1";
    return std::make_unique<ChildProcess>("/bin/sh", std::vector<std::string>{"-c", cmd});
  }

  // Runs a helper program to completion; its exit code (nullopt on timeout).
  std::optional<int> RunChild(const char* program, std::vector<std::string> args,
                              std::chrono::milliseconds timeout = 40s) {
    args.insert(args.begin(), {"--run", run_});
    ChildProcess child(program, args);
    return child.Wait(timeout);
  }

  // Newest ReplayStats that satisfies pred, waiting up to timeout (stats come about once a second).
  std::optional<Stats> WaitStats(const std::function<bool(const Stats&)>& pred,
                                 std::chrono::milliseconds timeout = 20s) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
      if (!stats_.Wait(100ms)) continue;
      std::optional<Stats> hit;
      stats_.Take([&](const dds::ReplayStats& m) {
        if (dds::GetString(m.header.run_id) != run_) return;
        Stats s;
        s.size = m.size;
        s.demo_count = m.demo_count;
        s.total_inserts = m.total_inserts;
        s.priority_max = m.priority_max;
        for (const auto& nv : dds::View(m.rejects))
          s.rejects[std::string(dds::GetString(nv.name))] = nv.value;
        last_ = s;
        if (pred(s)) hit = s;
      });
      if (hit) return hit;
    }
    return std::nullopt;
  }

  std::string run_;
  fs::path dir_;
  dds::Node node_;
  dds::Reader<dds::ReplayStats> stats_;
  Stats last_;
};

TEST_F(ReplayProcessTest, FakeActorToFakeLearner) {
  const fs::path config = WriteConfig("min_size_to_sample: 1000", false);
  auto server = StartServer(config, false, "server.log");
  ASSERT_TRUE(WaitStats([](const Stats&) { return true; })) << "server never published stats:\n"
                                                            << ReadText(dir_ / "server.log");

  // 2 envs × 4 chunks × 50 steps, then 3 chunks the DDS edge rejects and 1 the table rejects.
  ASSERT_EQ(RunChild(APPRENTICE_FAKE_ACTOR, {"--id", "actor-0", "--actor", "0", "--envs", "2",
                                             "--chunks", "4", "--steps", "50", "--malformed"}),
            0);
  auto s = WaitStats([](const Stats& s) { return s.size == 400 && s.DdsRejectTotal() == 3; });
  ASSERT_TRUE(s) << "size " << last_.size << ", dds rejects " << last_.DdsRejectTotal();
  EXPECT_EQ(s->Reject("dds.non_finite"), 1);
  EXPECT_EQ(s->Reject("dds.bad_dimensions"), 1);
  EXPECT_EQ(s->Reject("dds.length_mismatch"), 1);
  EXPECT_TRUE(WaitStats([](const Stats& s) { return s.Reject("evaluation") == 1; }, 5s))
      << "table-level reject not counted";

  // 400 < min_size_to_sample 1000: the learner gets NOT_READY, not silence.
  const fs::path not_ready = dir_ / "not_ready.txt";
  EXPECT_EQ(RunChild(APPRENTICE_FAKE_LEARNER, {"--mode", "not-ready", "--out", not_ready.string()}),
            0);
  auto nr = ReadResult(not_ready);
  EXPECT_EQ(nr["status"], "NOT_READY") << nr["error"];

  // A second actor: 2 envs × 16 chunks × 50 → 2000 agent steps in all.
  ASSERT_EQ(RunChild(APPRENTICE_FAKE_ACTOR, {"--id", "actor-1", "--actor", "1", "--envs", "2",
                                             "--chunks", "16", "--steps", "50"}),
            0);
  ASSERT_TRUE(WaitStats([](const Stats& s) { return s.size == 2000; })) << last_.size;

  const fs::path sampled = dir_ / "sample.txt";
  EXPECT_EQ(RunChild(APPRENTICE_FAKE_LEARNER,
                     {"--mode", "sample", "--out", sampled.string(), "--stream-steps", "200", "800",
                      "--envs", "2", "--batches", "20"}),
            0);
  auto r = ReadResult(sampled);
  EXPECT_EQ(r["error"], "");
  EXPECT_EQ(r["sequences"], "5120");
  EXPECT_EQ(r["content_errors"], "0");
  EXPECT_EQ(r["bad_requests_answered"], "2");
  EXPECT_EQ(r["hot_wrong_content"], "0");
  // Priority 1e4 among 1999 steps at 1: P = 1e4^α / (1e4^α + 1999) with α = 0.6 ≈ 0.1116 per
  // draw; 2560 draws give σ ≈ 0.0062, tolerance 5σ.
  const double draws = std::stod(r["hot_draws"].empty() ? "0" : r["hot_draws"]);
  ASSERT_EQ(draws, 2560);
  const double share = std::stod(r["hot_hits"]) / draws;
  const double hot_w = std::pow(1e4, 0.6);
  EXPECT_NEAR(share, hot_w / (hot_w + 1999.0), 0.031);

  // The server applied the update, rejected the malformed update and request, and still serves.
  s = WaitStats([](const Stats& s) { return s.priority_max == 1e4 && s.DdsRejectTotal() == 5; });
  ASSERT_TRUE(s) << "priority_max " << last_.priority_max << ", dds rejects "
                 << last_.DdsRejectTotal();
  EXPECT_EQ(s->Reject("dds.length_mismatch"), 2);  // the chunk and the priority update
  EXPECT_EQ(s->Reject("dds.bad_dimensions"), 2);   // the chunk and sequence_length 1
  EXPECT_EQ(s->size, 2000u);
  EXPECT_FALSE(server->Wait(0ms).has_value()) << ReadText(dir_ / "server.log");
  server->Signal(SIGTERM);
  EXPECT_EQ(server->Wait(20s), 0) << ReadText(dir_ / "server.log");
}

// demos.episodes seeds the tables with the file's first episodes only (studies of 1, 5 or 20
// demonstrations from one file).
TEST_F(ReplayProcessTest, SeedsOnlyTheFirstDemoEpisodes) {
  demos::DemoDataset demos = testing::MakeDemos(11, 3, 2, 30);
  demos.task = "hopper";
  demos::WriteDataset((dir_ / "demos.h5").string(), demos);
  auto server = StartServer(WriteConfig("min_size_to_sample: 100", true, 1), false, "server.log");
  ASSERT_TRUE(WaitStats([](const Stats& s) { return s.demo_count > 0; }))
      << ReadText(dir_ / "server.log");
  EXPECT_EQ(last_.demo_count, 30u) << ReadText(dir_ / "server.log");
  server->Signal(SIGTERM);
  EXPECT_EQ(server->Wait(20s), 0) << ReadText(dir_ / "server.log");
  EXPECT_NE(ReadText(dir_ / "server.log").find("(1 of the file's 2 episodes)"), std::string::npos);
}

TEST_F(ReplayProcessTest, CheckpointOnSigtermResumeAndCorruption) {
  demos::DemoDataset demos = testing::MakeDemos(11, 3, 2, 30);
  demos.task = "hopper";
  demos::WriteDataset((dir_ / "demos.h5").string(), demos);
  const fs::path config = WriteConfig("min_size_to_sample: 100", true);
  {
    auto server = StartServer(config, false, "first.log");
    ASSERT_TRUE(WaitStats([](const Stats& s) { return s.demo_count == 60; }))
        << ReadText(dir_ / "first.log");
    ASSERT_EQ(RunChild(APPRENTICE_FAKE_ACTOR, {"--id", "actor-0", "--actor", "0", "--envs", "2",
                                               "--chunks", "3", "--steps", "50"}),
              0);
    ASSERT_TRUE(WaitStats([](const Stats& s) { return s.size == 360; })) << last_.size;
    EXPECT_FALSE(fs::exists(CheckpointPath()));  // every_s 0: only on signal
    server->Signal(SIGTERM);
    ASSERT_EQ(server->Wait(20s), 0) << ReadText(dir_ / "first.log");
  }
  ASSERT_TRUE(fs::exists(CheckpointPath()));
  {
    auto server = StartServer(config, true, "resumed.log");
    auto s = WaitStats([](const Stats&) { return true; });
    ASSERT_TRUE(s) << ReadText(dir_ / "resumed.log");
    EXPECT_EQ(s->size, 360u);
    EXPECT_EQ(s->demo_count, 60u);
    EXPECT_EQ(s->total_inserts, 300u);
    // The restored steps are served with their content.
    const fs::path sampled = dir_ / "sample.txt";
    EXPECT_EQ(RunChild(APPRENTICE_FAKE_LEARNER,
                       {"--mode", "sample", "--out", sampled.string(), "--stream-steps", "150",
                        "--envs", "2", "--batches", "4", "--demo-count", "60"}),
              0);
    auto r = ReadResult(sampled);
    EXPECT_EQ(r["error"], "");
    EXPECT_EQ(r["content_errors"], "0");
    EXPECT_NE(r["demo_sequences"], "0");
    server->Signal(SIGTERM);
    ASSERT_EQ(server->Wait(20s), 0) << ReadText(dir_ / "resumed.log");
  }
  // A flipped byte in the manifest, then a truncated and a flipped journal log: exit non-zero
  // with a message naming the damaged file.
  fs::path journal;
  for (const auto& e : fs::directory_iterator(CheckpointPath().string() + ".journal")) {
    if (e.path().extension() == ".log") journal = e.path();
  }
  ASSERT_FALSE(journal.empty());
  const std::string good_manifest = ReadText(CheckpointPath());
  const std::string good_journal = ReadText(journal);
  ASSERT_GT(good_journal.size(), 10000u);  // the 300 agent rows are in the journal
  for (int variant = 0; variant < 3; ++variant) {
    const fs::path damaged = variant == 0 ? CheckpointPath() : journal;
    std::string bad = variant == 0 ? good_manifest : good_journal;
    if (variant == 1) {
      bad.resize(bad.size() - 100);
    } else {
      bad[bad.size() / 2] ^= 0x5a;
    }
    for (const auto& [file, text] :
         {std::pair{CheckpointPath(), good_manifest}, std::pair{journal, good_journal}}) {
      std::ofstream out(file, std::ios::binary | std::ios::trunc);
      out << (file == damaged ? bad : text);
    }
    const std::string log = "corrupt" + std::to_string(variant) + ".log";
    auto server = StartServer(config, true, log);
    const auto code = server->Wait(30s);
    ASSERT_TRUE(code.has_value()) << "server kept running on a corrupted checkpoint";
    EXPECT_NE(*code, 0);
    const std::string text = ReadText(dir_ / log);
    EXPECT_NE(text.find(damaged.string()), std::string::npos) << text;
    EXPECT_NE(text.find("checkpoint"), std::string::npos) << text;
    EXPECT_EQ(text.find("serving run"), std::string::npos) << "served from a corrupt file";
  }
}

}  // namespace
}  // namespace apprentice::replay
