// A fake actor process for the replay end-to-end tests: publishes the synthetic streams of
// tests/replay/fake_data.h (chunk by chunk, environments interleaved), optionally followed by
// malformed chunks, waits until the server acknowledged them, and exits 0 (1 on failure).
//   replay_fake_actor --run RUN --id actor-0 --actor 0 --envs 2 --chunks 4 --steps 50 [--malformed]
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>

#include "core/dds/node.h"
#include "core/dds/writer.h"
#include "tests/replay/fake_data.h"

using namespace apprentice;
using namespace std::chrono_literals;

int main(int argc, char** argv) {
  CLI::App app{"replay_fake_actor"};
  std::string run, id = "actor-0";
  uint32_t actor = 0, envs = 2, chunks = 4, steps = 50, obs_dim = 11, act_dim = 3;
  bool malformed = false;
  app.add_option("--run", run)->required();
  app.add_option("--id", id);
  app.add_option("--actor", actor);
  app.add_option("--envs", envs);
  app.add_option("--chunks", chunks);
  app.add_option("--steps", steps);
  app.add_option("--obs-dim", obs_dim);
  app.add_option("--act-dim", act_dim);
  app.add_flag("--malformed", malformed,
               "then 3 chunks the DDS edge rejects and 1 the table rejects (kEvaluation)");
  CLI11_PARSE(app, argc, argv);
  try {
    dds::Node node({0, run, id});
    dds::Writer<dds::TrajectoryChunk> writer(node);
    if (!writer.WaitForReaders(1, 20s)) {
      std::fprintf(stderr, "fake actor: no replay server matched\n");
      return 1;
    }
    auto publish = [&](replay::testing::OwnedChunk& c) {
      dds::TrajectoryChunk msg{};
      replay::fake::Fill(c, msg);
      if (writer.Write(msg) != dds::WriteResult::kOk) {
        throw std::runtime_error("write timed out (flow control)");
      }
    };
    for (uint32_t k = 0; k < chunks; ++k) {
      for (uint32_t e = 0; e < envs; ++e) {
        auto c = replay::fake::StreamChunk(actor, e, uint64_t{k} * steps, steps, obs_dim, act_dim);
        publish(c);
      }
    }
    if (malformed) {
      auto nan = replay::fake::StreamChunk(actor, 99, 0, 10, obs_dim, act_dim);
      nan.observations[3] = std::numeric_limits<float>::quiet_NaN();
      publish(nan);
      auto dims = replay::fake::StreamChunk(actor, 99, 0, 10, obs_dim - 1, act_dim);
      publish(dims);
      auto lengths = replay::fake::StreamChunk(actor, 99, 0, 10, obs_dim, act_dim);
      lengths.actions.pop_back();
      publish(lengths);
      // Well formed, but an evaluator's chunk: the DDS layer accepts it, the table does not.
      auto evaluation = replay::fake::StreamChunk(actor, 98, 0, 10, obs_dim, act_dim);
      evaluation.evaluation = true;
      publish(evaluation);
    }
    if (!writer.WaitForAcks(20s)) {
      std::fprintf(stderr, "fake actor: chunks not acknowledged\n");
      return 1;
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fake actor: %s\n", e.what());
    return 1;
  }
}
