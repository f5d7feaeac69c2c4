// Peers of the replay benchmark (scripts/bench/replay.sh), each its own process:
//   publish  actor-like: Hopper-sized chunks (obs 11, act 3) from --envs streams for --seconds
//   learn    learner-like: --inflight requests of --batch × --seq outstanding for --seconds;
//            prints batches/s and the request→reply latency percentiles
//   stats    watches ReplayStats for --seconds; prints the insert rate the server counted
//            (steady windows only) and the final size
// Every figure is printed as "key=value" on one line for the script to pick up.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <deque>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "core/dds/node.h"
#include "core/dds/reader.h"
#include "core/dds/sequence.h"
#include "core/dds/writer.h"
#include "tests/replay/fake_data.h"

using namespace apprentice;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

namespace {

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

int Publish(dds::Node& node, double seconds, uint32_t envs, uint32_t chunk, uint32_t actor) {
  dds::Writer<dds::TrajectoryChunk> writer(node);
  if (!writer.WaitForReaders(1, 20s)) {
    std::fprintf(stderr, "publish: no server\n");
    return 1;
  }
  std::vector<replay::testing::OwnedChunk> chunks;
  for (uint32_t e = 0; e < envs; ++e)
    chunks.push_back(replay::fake::StreamChunk(actor, e, 0, chunk, 11, 3));
  uint64_t sent = 0, timeouts = 0;
  const auto start = Clock::now();
  const auto end =
      start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
  dds::TrajectoryChunk msg{};
  while (Clock::now() < end) {
    for (uint32_t e = 0; e < envs; ++e) {
      replay::fake::Fill(chunks[e], msg);
      msg.episode_id = sent;
      if (writer.Write(msg) == dds::WriteResult::kOk) {
        ++sent;
      } else {
        ++timeouts;
      }
    }
  }
  const double s = Seconds(Clock::now() - start);
  writer.WaitForAcks(10s);
  std::printf("published_steps=%llu published_steps_per_s=%.0f write_timeouts=%llu\n",
              static_cast<unsigned long long>(sent * chunk), sent * chunk / s,
              static_cast<unsigned long long>(timeouts));
  return 0;
}

int Learn(dds::Node& node, double seconds, uint32_t batch, uint32_t seq, uint32_t inflight) {
  dds::Writer<dds::SampleRequest> requests(node);
  dds::Reader<dds::SampleReply> replies(node, dds::TopicTraits<dds::SampleReply>::kName,
                                        dds::TopicKind::kStream, {}, 16);
  if (!requests.WaitForReaders(1, 20s)) {
    std::fprintf(stderr, "learn: no server\n");
    return 1;
  }
  const auto wait_writer = Clock::now() + 20s;
  while (replies.MatchedWriters() < 1 && Clock::now() < wait_writer)
    std::this_thread::sleep_for(5ms);
  std::map<uint64_t, Clock::time_point> pending;
  uint64_t next_id = 0, ok = 0, not_ok = 0, sequences = 0;
  std::vector<double> latency_ms;
  auto send = [&] {
    dds::SampleRequest req{};
    req.request_id = ++next_id;
    dds::SetString(req.table, "prioritized");
    req.batch_size = batch;
    req.sequence_length = seq;
    req.timeout_ms = 1000;
    pending[req.request_id] = Clock::now();
    requests.Write(req);
  };
  // Warm-up (discovery, first allocations) is not measured.
  const auto warm_end = Clock::now() + 500ms;
  const auto end = warm_end + std::chrono::duration_cast<Clock::duration>(
                                  std::chrono::duration<double>(seconds));
  bool measuring = false;
  Clock::time_point start;
  while (pending.size() < inflight) send();
  while (true) {
    const auto now = Clock::now();
    if (!measuring && now >= warm_end) {
      measuring = true;
      start = now;
      ok = not_ok = sequences = 0;
      latency_ms.clear();
    }
    if (now >= end) break;
    if (!replies.Wait(100ms)) continue;
    replies.Take([&](const dds::SampleReply& r) {
      auto it = pending.find(r.request_id);
      if (it == pending.end() || dds::GetString(r.requester_id) != node.sender_id()) return;
      latency_ms.push_back(Seconds(Clock::now() - it->second) * 1e3);
      pending.erase(it);
      if (r.status == apprentice_msg_SAMPLE_OK && r.batch_size == batch) {
        ++ok;
        sequences += r.batch_size;
      } else {
        ++not_ok;
      }
    });
    while (pending.size() < inflight) send();
  }
  const double s = Seconds(Clock::now() - start);
  std::sort(latency_ms.begin(), latency_ms.end());
  auto pct = [&](double q) {
    return latency_ms.empty() ? 0.0
                              : latency_ms[std::min(latency_ms.size() - 1,
                                                    static_cast<size_t>(q * latency_ms.size()))];
  };
  std::printf(
      "batches_per_s=%.1f sequences_per_s=%.0f p50_ms=%.3f p99_ms=%.3f not_ok=%llu inflight=%u\n",
      ok / s, sequences / s, pct(0.50), pct(0.99), static_cast<unsigned long long>(not_ok),
      inflight);
  return 0;
}

int Watch(dds::Node& node, double seconds) {
  dds::Reader<dds::ReplayStats> reader(node);
  struct Point {
    int64_t stamp_ns;
    uint64_t inserts;
  };
  std::vector<Point> points;
  uint64_t size = 0, capacity = 0, rejects = 0;
  const auto end = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                      std::chrono::duration<double>(seconds));
  while (Clock::now() < end) {
    if (!reader.Wait(100ms)) continue;
    reader.Take([&](const dds::ReplayStats& m) {
      points.push_back({m.header.stamp_ns, m.total_inserts});
      size = m.size;
      capacity = m.capacity;
      rejects = 0;
      for (const auto& nv : dds::View(m.rejects)) rejects += static_cast<uint64_t>(nv.value);
    });
  }
  // Steady windows only: from the first reading that saw inserts to the one before the last
  // increase (that last window is cut short by the publishers stopping).
  size_t first = points.size(), last = 0;
  for (size_t i = 0; i < points.size(); ++i) {
    if (points[i].inserts > 0 && first == points.size()) first = i;
    if (i > 0 && points[i].inserts > points[i - 1].inserts) last = i - 1;
  }
  double rate = 0.0;
  if (first < last) {
    rate = static_cast<double>(points[last].inserts - points[first].inserts) /
           ((points[last].stamp_ns - points[first].stamp_ns) * 1e-9);
  }
  std::printf(
      "inserts_per_s=%.0f size=%llu capacity=%llu total_inserts=%llu rejects=%llu windows=%zu\n",
      rate, static_cast<unsigned long long>(size), static_cast<unsigned long long>(capacity),
      static_cast<unsigned long long>(points.empty() ? 0 : points.back().inserts),
      static_cast<unsigned long long>(rejects), first < last ? last - first : 0);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"replay_bench_peer"};
  std::string mode, run, id;
  double seconds = 5;
  uint32_t envs = 8, chunk = 128, actor = 0, batch = 256, seq = 11, inflight = 4;
  app.add_option("mode", mode)->required()->check(CLI::IsMember({"publish", "learn", "stats"}));
  app.add_option("--run", run)->required();
  app.add_option("--id", id);
  app.add_option("--seconds", seconds);
  app.add_option("--envs", envs);
  app.add_option("--chunk", chunk);
  app.add_option("--actor", actor);
  app.add_option("--batch", batch);
  app.add_option("--seq", seq);
  app.add_option("--inflight", inflight);
  CLI11_PARSE(app, argc, argv);
  if (id.empty()) id = mode + "-" + std::to_string(::getpid());
  try {
    dds::Node node({0, run, id});
    if (mode == "publish") return Publish(node, seconds, envs, chunk, actor);
    if (mode == "learn") return Learn(node, seconds, batch, seq, std::max(1u, inflight));
    return Watch(node, seconds);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "replay_bench_peer %s: %s\n", mode.c_str(), e.what());
    return 1;
  }
}
