// apprentice-replay-server: prioritized replay seeded with demonstrations, served over DDS.
//   apprentice-replay-server --config configs/x.yaml [--resume] [--set
//   replay.tables.prioritized.capacity=200000] [--shard K]
// Shards (replay.shards = N > 1): the server owns shard K; its chunks, sample requests, replies
// and priority updates travel in the shard's partition, its sender id is <dds.replay_id>-K, its
// checkpoint <path stem>-K<ext>, and only shard 0 holds the demonstrations
// (replay_server/README.md, Shards).
// Checkpoints: every replay.checkpoint.every_s seconds, on SIGTERM/SIGINT, and on the
// "checkpoint" control command; --resume restores replay.checkpoint.path at start.
// Exit codes: 0 ok, 1 runtime failure, 2 usage or config error (bad demonstrations included).
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <thread>

#include "core/common/error.h"
#include "core/common/signals.h"
#include "core/dds/node.h"
#include "core/replay/shards.h"
#include "core/runtime/config_check.h"
#include "core/runtime/control_listener.h"
#include "core/runtime/process_main.h"
#include "core/runtime/resume.h"
#include "replay_server/replay_service.h"
#include "replay_server/table.h"

using namespace apprentice;

int main(int argc, char** argv) {
  CLI::App app{"apprentice-replay-server: prioritized replay with demonstrations over DDS"};
  runtime::CommonOptions common;
  runtime::AddCommonOptions(app, common);
  bool resume = false;
  app.add_flag("--resume", resume, "restore replay.checkpoint.path before serving");
  int shard = 0;
  app.add_option("--shard", shard, "the shard this server owns, 0..replay.shards-1 (default 0)")
      ->check(CLI::Range(0, replay::kMaxReplayShards - 1));
  if (auto code = runtime::ParseCommandLine(app, argc, argv)) return *code;
  const runtime::ConfigReaders readers{
      {"replay"}, [](const Config& c) {
        for (const auto& table : replay::ReplayServiceConfigFrom(c).tables)
          replay::CheckTableOptions(table);
        replay::ReadReplayShards(c);
      }};
  return runtime::RunGuarded("replay", common, [&] {
    if (auto code = runtime::AnswerConfigQuery(common, readers)) {
      // The launcher starts this many servers (scripts/launch_cluster.sh).
      if (common.plan && *code == 0)
        std::printf("replay.shards=%d\n", replay::ReadReplayShards(runtime::LoadConfig(common)));
      return *code;
    }
    const Config config = runtime::LoadConfig(common);
    runtime::CheckProcessConfig(config, readers);
    replay::ReplayServiceConfig service_config = replay::ReplayServiceConfigFrom(config);
    service_config.resumed = resume;
    const int shards = replay::ReadReplayShards(config);
    if (shard >= shards)
      throw Error(ErrorCode::kConfig, "--shard " + std::to_string(shard) + ": replay.shards is " +
                                          std::to_string(shards) + " (shards 0.." +
                                          std::to_string(shards - 1) + ")");
    service_config.checkpoint_path =
        replay::ShardCheckpointPath(service_config.checkpoint_path, shard, shards);
    // Demonstrations in one shard only: replicated, they would weigh N times in the union.
    if (shard > 0) service_config.demos_path.clear();
    const std::string run = runtime::RunName(config);
    const std::string replay_id = runtime::ReadDdsTrust(config).replay_id;
    service_config.shard = shard;
    service_config.replay_id = replay_id;  // peers' rate-limiter counts only from <replay_id>-K
    dds::Node node(
        {runtime::DomainId(config), run,
         runtime::SenderId(common, replay::ShardSenderId(replay_id.empty() ? "replay" : replay_id,
                                                         shard, shards)),
         replay::ShardServerPartitions(run, shard, shards)});
    // Shard K of a sharded run is trusted as <dds.replay_id>-K.
    runtime::WarnIfUntrusted(
        node.sender_id(), replay_id.empty() ? "" : replay::ShardSenderId(replay_id, shard, shards),
        "replay server", "dds.replay_id", "the learner will ignore its replies");
    if (shards > 1)
      spdlog::info("shard {} of {} (partition {}){}", shard, shards,
                   replay::ShardPartition(run, shard, shards),
                   shard == 0 ? ", with the demonstrations" : ", no demonstrations");
    replay::ReplayService service(node, service_config);
    if (resume) {
      if (service_config.checkpoint_path.empty()) {
        throw Error(ErrorCode::kConfig,
                    config.source() + ": field 'replay.checkpoint.path': required by --resume");
      }
      runtime::ResumeFrom(service_config.checkpoint_path, "replay server", common.allow_fresh,
                          [&] { service.RestoreFrom(service_config.checkpoint_path); });
    }
    runtime::ControlListener control(node, "replay");
    service.Start();
    spdlog::info("serving run '{}' (obs {} act {})", node.run_id(), service_config.obs_dim,
                 service_config.act_dim);
    auto last_checkpoint = std::chrono::steady_clock::now();
    bool stop = false;
    while (!stop && !TerminationRequested()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      bool checkpoint = false;
      for (runtime::Command c : control.Poll()) {
        if (c == runtime::Command::kStop) stop = true;
        if (c == runtime::Command::kCheckpoint) checkpoint = true;
      }
      const double since =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - last_checkpoint).count();
      if (service_config.checkpoint_every_s > 0 && since >= service_config.checkpoint_every_s) {
        checkpoint = true;
      }
      if (checkpoint) {
        try {
          service.WriteCheckpointNow();
        } catch (const Error& e) {
          // Serving goes on; the next checkpoint is a full one. Only the last one, at exit, fails
          // the process.
          spdlog::error("checkpoint failed: {}", e.what());
        }
        last_checkpoint = std::chrono::steady_clock::now();
      }
    }
    spdlog::info("stopping ({})", stop ? "stop command" : "signal");
    service.Stop();
    service.WriteCheckpointNow();
    return 0;
  });
}
