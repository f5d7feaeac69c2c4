// The cost of a replay checkpoint against the table's capacity: a full copy (what every
// checkpoint cost before the journal) and an incremental one after a fixed amount of work
// (--steps inserted, --updates priority updates on distinct older rows). Hopper dims (obs 11,
// act 3), chunks of 100 steps, a full table. Prints one line per capacity and the RESULT line of
// scripts/bench.sh replay_checkpoint.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "replay_server/checkpoint.h"
#include "replay_server/table.h"
#include "tests/replay/test_util.h"

namespace {

using namespace apprentice::replay;
using Clock = std::chrono::steady_clock;

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

struct Figures {
  double full_s = 0, incremental_s = 0;
  double full_mb = 0, incremental_mb = 0;
};

Figures Measure(size_t capacity, uint32_t steps, uint32_t updates, int rounds,
                const std::string& dir) {
  constexpr uint32_t kObs = 11, kAct = 3, kChunk = 100;
  TableOptions o;
  o.obs_dim = kObs;
  o.act_dim = kAct;
  o.capacity = capacity;
  o.max_chunk_steps = kChunk;
  Table table(o);
  float start = 0;
  uint64_t chunk_index = 0;
  auto insert = [&](size_t n) {
    for (size_t i = 0; i < n; i += kChunk) {
      auto chunk = testing::MakeChunk(kObs, kAct, kChunk, start, true,
                                      {{kChunk - 1, step_flags::kTruncated}});
      chunk.env_index = static_cast<uint32_t>(chunk_index++ % 16);
      table.Insert(chunk.view(), std::chrono::milliseconds(100));
      start += kChunk;
    }
  };
  insert(capacity);
  std::mt19937_64 rng(1);
  const std::string path = dir + "/replay.ckpt";
  CheckpointStore store(path);
  Figures f;
  std::vector<double> full_s, incremental_s;
  for (int r = 0; r < rounds; ++r) {
    auto t0 = Clock::now();
    const auto full = store.Write({&table}, /*full=*/true);
    full_s.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
    f.full_mb = static_cast<double>(full.bytes_written) / 1e6;

    insert(steps);
    const TableStats st = table.Stats();
    const uint64_t next = st.total_inserts, oldest = next - capacity;
    std::vector<uint64_t> keys(updates);
    std::vector<float> priorities(updates);
    for (uint32_t i = 0; i < updates; ++i) {  // distinct older rows
      keys[i] =
          oldest + (static_cast<uint64_t>(i) * (capacity - steps)) / std::max<uint32_t>(updates, 1);
      priorities[i] = std::uniform_real_distribution<float>(0.1f, 2.0f)(rng);
    }
    table.UpdatePriorities(keys, priorities);
    t0 = Clock::now();
    const auto incremental = store.Write({&table});
    incremental_s.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
    f.incremental_mb = static_cast<double>(incremental.bytes_written) / 1e6;
  }
  f.full_s = Median(full_s);
  f.incremental_s = Median(incremental_s);
  return f;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Replay checkpoint cost: full copy vs incremental journal, at several capacities"};
  std::vector<size_t> capacities = {100000, 1000000};
  uint32_t steps = 10000, updates = 10000;
  int rounds = 5;
  std::string dir = std::filesystem::temp_directory_path().string() + "/apprentice-ckpt-bench-" +
                    std::to_string(::getpid());
  app.add_option("--capacities", capacities, "table capacities (agent steps)");
  app.add_option("--steps", steps, "steps inserted between checkpoints")
      ->check(CLI::Range(100u, 10000000u));
  app.add_option("--updates", updates,
                 "priority updates (distinct older rows) between checkpoints");
  app.add_option("--rounds", rounds, "measurements per capacity (the median is printed)")
      ->check(CLI::PositiveNumber);
  app.add_option("--dir", dir, "scratch directory (removed afterwards)");
  CLI11_PARSE(app, argc, argv);

  std::string result = "RESULT replay_checkpoint";
  std::vector<Figures> all;
  for (size_t capacity : capacities) {
    std::filesystem::create_directories(dir);
    const Figures f = Measure(capacity, steps, updates, rounds, dir);
    std::filesystem::remove_all(dir);
    std::printf(
        "capacity %8zu: full %.3f s (%.1f MB)   incremental %.4f s (%.2f MB) after %u steps + %u "
        "updates\n",
        capacity, f.full_s, f.full_mb, f.incremental_s, f.incremental_mb, steps, updates);
    std::fflush(stdout);
    const std::string tag = capacity % 1000000 == 0 ? std::to_string(capacity / 1000000) + "m"
                                                    : std::to_string(capacity / 1000) + "k";
    char buf[160];
    std::snprintf(buf, sizeof buf, " full_s_%s=%.4f incremental_s_%s=%.4f", tag.c_str(), f.full_s,
                  tag.c_str(), f.incremental_s);
    result += buf;
    all.push_back(f);
  }
  if (all.size() >= 2) {
    char buf[160];
    // How much each grows from the smallest to the largest capacity (1.0: not at all).
    std::snprintf(buf, sizeof buf, " full_growth=%.2f incremental_growth=%.2f",
                  all.back().full_s / all.front().full_s,
                  all.back().incremental_s / all.front().incremental_s);
    result += buf;
  }
  std::printf("%s\n", result.c_str());
  return 0;
}
