// Throughput between two processes over DDS, for scripts/bench/dds.sh:
//   dds_throughput pub  --run R --kind chunk|weights --seconds S
//   dds_throughput sub  --run R --kind chunk|weights --seconds S
//   dds_throughput settings: joins both of a run's domains and prints the bulk domain's Cyclone
//     settings (what bench.sh reports; Cyclone's own "config" trace lists all it uses)
// The subscriber counts what it receives per one-second interval from its first sample on and
// prints one line "msgs_per_s=... mb_per_s=... intervals=... total_msgs_per_s=... count=...":
// the rates are the median of the per-second rates with the first and last interval dropped,
// as ddsperf reports its rate (so start-up and the tail count the same way on both sides);
// total_msgs_per_s is the plain average from first to last sample, for reference. Both use the
// reliable keep-all stream QoS (as ddsperf -k all). As ddsperf by default, the chunk publisher
// uses write batching (--no-batch: without) and the subscriber takes on Cyclone's receive thread
// with Reader::Listen (--waitset: Wait/Take on its own thread, with the reader's coalesced
// wake-ups as a bulk topic; --max-take: samples per take, as the replay server's 8).
#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "core/dds/node.h"
#include "core/dds/reader.h"
#include "core/dds/security.h"
#include "core/dds/writer.h"
#include "tests/dds/sample_builders.h"

using namespace apprentice;
using namespace apprentice::dds;
using Clock = std::chrono::steady_clock;

namespace {

// Topics of their own, except with DDS Security on (bench.sh dds --secure): then the production
// names, which the run's permissions grant and its governance encrypts.
const char* ChunkTopic() {
  return CurrentSecurity() ? TopicTraits<TrajectoryChunk>::kName : "apprentice_bench_chunks";
}
const char* WeightsTopic() {
  return CurrentSecurity() ? TopicTraits<PolicyWeights>::kName : "apprentice_bench_weights";
}

// A Hopper chunk of 64 steps: ~4.2 KiB serialized.
size_t ChunkBytes(const TrajectoryChunk& c) {
  return 4 * (c.observations._length + c.actions._length + c.rewards._length +
              c.dense_rewards._length + c.boundary_next_observations._length +
              c.boundary_steps._length) +
         c.step_flags._length + 200;
}

int Publish(Node& node, const std::string& kind, double seconds, const QosOptions& qos, bool batch,
            int flush_every) {
  const auto deadline = Clock::now() + std::chrono::duration<double>(seconds);
  uint64_t sent = 0;
  if (kind == "chunk") {
    QosOptions chunk_qos = qos;
    chunk_qos.write_batching = batch;
    Writer<TrajectoryChunk> w(node, ChunkTopic(), TopicKind::kStream, chunk_qos);
    if (!w.WaitForReaders(1, std::chrono::seconds(10))) return 1;
    testing::ChunkBuilder b;
    b.steps = 64;
    auto& chunk = b.Build();
    std::fprintf(stderr, "pub: chunk of %zu bytes\n", ChunkBytes(chunk));
    // Flush every flush_every writes, as an actor with that many envs flushes once per step.
    while (Clock::now() < deadline) {
      if (w.Write(chunk) == WriteResult::kOk) ++sent;
      if (flush_every > 0 && sent % static_cast<uint64_t>(flush_every) == 0) w.Flush();
    }
    w.Flush();
  } else {
    Writer<PolicyWeights> w(node, WeightsTopic(), TopicKind::kStream, qos);
    if (!w.WaitForReaders(1, std::chrono::seconds(10))) return 1;
    testing::WeightsBuilder b;
    auto& weights = b.Build(1, 76800);  // 300 KiB of parameters
    while (Clock::now() < deadline) {
      weights.version++;
      if (w.Write(weights) == WriteResult::kOk) ++sent;
    }
  }
  std::fprintf(stderr, "pub: sent %llu\n", static_cast<unsigned long long>(sent));
  return 0;
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

template <typename T>
int Subscribe(Node& node, const char* topic, double seconds, size_t (*bytes)(const T&),
              const QosOptions& qos, bool listen, size_t max_take) {
  Reader<T> r(node, topic, TopicKind::kStream, qos, max_take);
  const auto stop = Clock::now() + std::chrono::duration<double>(seconds + 10);
  // Written by whichever thread receives (Cyclone's in listener mode), read by this one.
  std::atomic<uint64_t> count{0}, total_bytes{0};
  std::atomic<int64_t> first_ns{0}, last_ns{0};
  auto on_sample = [&](const T& s) {
    const int64_t now = Clock::now().time_since_epoch().count();
    if (count.load(std::memory_order_relaxed) == 0) first_ns.store(now);
    total_bytes.fetch_add(bytes(s), std::memory_order_relaxed);
    last_ns.store(now, std::memory_order_relaxed);
    count.fetch_add(1, std::memory_order_release);
  };
  if (listen) r.Listen(on_sample);
  // Per-second intervals from the first sample on: [tick, tick + 1 s).
  Clock::time_point tick{};
  bool ticking = false;
  uint64_t tick_count = 0, tick_bytes = 0, seen = 0;
  std::vector<double> rates, mb_rates;
  auto idle_since = Clock::now();
  auto close_intervals = [&](Clock::time_point now) {
    const uint64_t c = count.load(std::memory_order_acquire), b = total_bytes.load();
    if (!ticking) {
      if (c == 0) return;
      ticking = true;
      tick = Clock::time_point(Clock::duration(first_ns.load()));
    }
    while (now - tick >= std::chrono::seconds(1)) {
      rates.push_back(static_cast<double>(c - tick_count));
      mb_rates.push_back(static_cast<double>(b - tick_bytes) / 1e6);
      tick += std::chrono::seconds(1);
      tick_count = c;
      tick_bytes = b;
    }
  };
  while (Clock::now() < stop) {
    if (listen) {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    } else if (r.Wait(std::chrono::milliseconds(20))) {
      r.Take(on_sample);
    }
    const auto now = Clock::now();
    close_intervals(now);
    const uint64_t c = count.load(std::memory_order_acquire);
    if (c != seen) {
      seen = c;
      idle_since = now;
    } else if (c > 0 && now - idle_since > std::chrono::milliseconds(500)) {
      break;
    }
  }
  r.StopListening();
  const uint64_t n = count.load(), nbytes = total_bytes.load();
  if (n < 2) {
    std::fprintf(stderr, "sub: received %llu samples\n", static_cast<unsigned long long>(n));
    return 1;
  }
  const auto first = Clock::time_point(Clock::duration(first_ns.load()));
  const auto last = Clock::time_point(Clock::duration(last_ns.load()));
  // The interval in progress when the stream stopped is partial: it is the tail. It and the
  // first one (warm-up) are dropped, as ddsperf drops its first and last.
  if (n > tick_count && last > tick) {
    const double part = std::chrono::duration<double>(last - tick).count();
    rates.push_back(static_cast<double>(n - tick_count) / part);
    mb_rates.push_back(static_cast<double>(nbytes - tick_bytes) / 1e6 / part);
  }
  std::string per_second;
  for (double k : rates)
    per_second += (per_second.empty() ? "" : ",") + std::to_string(static_cast<long>(k));
  dds_sample_rejected_status_t rejected{};
  dds_get_sample_rejected_status(r.handle(), &rejected);
  std::fprintf(stderr, "sub: per-second rates %s; samples rejected by a full reader %d\n",
               per_second.c_str(), static_cast<int>(rejected.total_count));
  if (rates.size() >= 3) {
    rates = std::vector<double>(rates.begin() + 1, rates.end() - 1);
    mb_rates = std::vector<double>(mb_rates.begin() + 1, mb_rates.end() - 1);
  }
  const double span = std::chrono::duration<double>(last - first).count();
  std::printf("msgs_per_s=%.1f mb_per_s=%.2f intervals=%zu total_msgs_per_s=%.1f count=%llu\n",
              Median(rates), Median(mb_rates), rates.size(), (n - 1) / span,
              static_cast<unsigned long long>(n));
  return 0;
}

size_t WeightsBytes(const PolicyWeights& w) { return 4 * (w.parameters._length + 22) + 300; }

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"DDS throughput between two processes (see scripts/bench/dds.sh)"};
  std::string role, run = "bench-dds", kind = "chunk";
  double seconds = 5;
  app.add_option("role", role, "pub, sub or settings")
      ->required()
      ->check(CLI::IsMember({"pub", "sub", "settings"}));
  app.add_option("--run", run, "run id (DDS partition)");
  app.add_option("--kind", kind, "chunk (~4 KiB) or weights (~300 KiB)")
      ->check(CLI::IsMember({"chunk", "weights"}));
  app.add_option("--seconds", seconds, "how long the publisher sends");
  QosOptions qos;
  app.add_option("--max-samples", qos.stream_max_samples, "reader resource limit");
  bool batch = true;
  int flush_every = 8;
  app.add_flag("--batch,!--no-batch", batch,
               "chunk writer with write batching, as ddsperf (default) or without");
  app.add_option("--flush-every", flush_every,
                 "with batching: flush after this many writes, as an actor with that many envs "
                 "does once per step (0: only when packets fill)");
  bool listen = true;
  app.add_flag("--listen,!--waitset", listen,
               "subscriber takes on Cyclone's receive thread, as ddsperf (default), or waits on "
               "a waitset in its own thread");
  size_t max_take = 256;
  app.add_option("--max-take", max_take, "subscriber: samples per take")
      ->check(CLI::Range(size_t{1}, size_t{4096}));
  CLI11_PARSE(app, argc, argv);
  try {
    Node node({0, run, role});
    if (role == "settings") {
      node.participant(/*bulk=*/true);
      std::printf("bulk_domain_config=%s\n", BulkDomainConfig().c_str());
      return 0;
    }
    if (role == "pub") return Publish(node, kind, seconds, qos, batch, flush_every);
    if (kind == "chunk")
      return Subscribe<TrajectoryChunk>(node, ChunkTopic(), seconds, ChunkBytes, qos, listen,
                                        max_take);
    return Subscribe<PolicyWeights>(node, WeightsTopic(), seconds, WeightsBytes, qos, listen,
                                    max_take);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dds_throughput: %s\n", e.what());
    return 1;
  }
}
