// Throughput between two processes over DDS, for scripts/bench/dds.sh:
//   dds_throughput pub  --run R --kind chunk|weights --seconds S
//   dds_throughput sub  --run R --kind chunk|weights --seconds S
// The subscriber prints one line "msgs_per_s=... mb_per_s=..." measured from its first to its
// last received sample; both use the reliable keep-all stream QoS (as ddsperf -k all).
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "core/dds/node.h"
#include "core/dds/reader.h"
#include "core/dds/writer.h"
#include "tests/dds/sample_builders.h"

using namespace apprentice;
using namespace apprentice::dds;
using Clock = std::chrono::steady_clock;

namespace {

constexpr const char* kChunkTopic = "apprentice_bench_chunks";
constexpr const char* kWeightsTopic = "apprentice_bench_weights";

// A Hopper chunk of 64 steps: ~4.2 KiB serialized.
size_t ChunkBytes(const TrajectoryChunk& c) {
  return 4 * (c.observations._length + c.actions._length + c.rewards._length +
              c.dense_rewards._length + c.boundary_next_observations._length +
              c.boundary_steps._length) + c.step_flags._length + 200;
}

int Publish(Node& node, const std::string& kind, double seconds, const QosOptions& qos) {
  const auto deadline = Clock::now() + std::chrono::duration<double>(seconds);
  uint64_t sent = 0;
  if (kind == "chunk") {
    Writer<TrajectoryChunk> w(node, kChunkTopic, TopicKind::kStream, qos);
    if (!w.WaitForReaders(1, std::chrono::seconds(10))) return 1;
    testing::ChunkBuilder b;
    b.steps = 64;
    auto& chunk = b.Build();
    std::fprintf(stderr, "pub: chunk of %zu bytes\n", ChunkBytes(chunk));
    while (Clock::now() < deadline)
      if (w.Write(chunk) == WriteResult::kOk) ++sent;
  } else {
    Writer<PolicyWeights> w(node, kWeightsTopic, TopicKind::kStream, qos);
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

template <typename T>
int Subscribe(Node& node, const char* topic, double seconds, size_t (*bytes)(const T&),
              const QosOptions& qos) {
  Reader<T> r(node, topic, TopicKind::kStream, qos, 256);
  const auto stop = Clock::now() + std::chrono::duration<double>(seconds + 10);
  uint64_t count = 0, total_bytes = 0;
  Clock::time_point first{}, last{};
  auto idle_since = Clock::now();
  while (Clock::now() < stop) {
    if (!r.Wait(std::chrono::milliseconds(200))) {
      if (count > 0 && Clock::now() - idle_since > std::chrono::milliseconds(500)) break;
      continue;
    }
    r.Take([&](const T& s) {
      if (count == 0) first = Clock::now();
      ++count;
      total_bytes += bytes(s);
    });
    last = idle_since = Clock::now();
  }
  if (count < 2) {
    std::fprintf(stderr, "sub: received %llu samples\n", static_cast<unsigned long long>(count));
    return 1;
  }
  const double span = std::chrono::duration<double>(last - first).count();
  std::printf("msgs_per_s=%.1f mb_per_s=%.2f count=%llu\n", (count - 1) / span,
              total_bytes / span / 1e6, static_cast<unsigned long long>(count));
  return 0;
}

size_t WeightsBytes(const PolicyWeights& w) { return 4 * (w.parameters._length + 22) + 300; }

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"DDS throughput between two processes (see scripts/bench/dds.sh)"};
  std::string role, run = "bench-dds", kind = "chunk";
  double seconds = 5;
  app.add_option("role", role, "pub or sub")->required()->check(CLI::IsMember({"pub", "sub"}));
  app.add_option("--run", run, "run id (DDS partition)");
  app.add_option("--kind", kind, "chunk (~4 KiB) or weights (~300 KiB)")
      ->check(CLI::IsMember({"chunk", "weights"}));
  app.add_option("--seconds", seconds, "how long the publisher sends");
  QosOptions qos;
  app.add_option("--max-samples", qos.stream_max_samples, "reader resource limit");
  CLI11_PARSE(app, argc, argv);
  try {
    Node node({0, run, role});
    if (role == "pub") return Publish(node, kind, seconds, qos);
    if (kind == "chunk") return Subscribe<TrajectoryChunk>(node, kChunkTopic, seconds, ChunkBytes, qos);
    return Subscribe<PolicyWeights>(node, kWeightsTopic, seconds, WeightsBytes, qos);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dds_throughput: %s\n", e.what());
    return 1;
  }
}
