// apprentice-ctl: send a control command to the processes of a run, save its policy, or write
// the provenance record of a launch.
//   apprentice-ctl --run NAME stop|pause|resume|checkpoint [--target ROLE_OR_ID] [--timeout S]
//   apprentice-ctl --run NAME snapshot --out FILE   save the newest policy weights of the run
//   apprentice-ctl provenance --config F [--set k=v ...] [--command "..."] --out FILE
//                                                   build, host, BLAS, libraries, resolved config
// With --secure DIR it joins a secure run as the operator identity (the only one allowed to
// publish Control).
// The options of the main command may come before or after the subcommand.
// Exit codes: 0 delivered (or saved, or written), 1 no process of the run answered in time (or
// the file cannot be written), 2 usage or config error.
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <optional>
#include <thread>

#include "core/common/error.h"
#include "core/common/signals.h"
#include "core/dds/node.h"
#include "core/dds/reader.h"
#include "core/dds/sequence.h"
#include "core/dds/writer.h"
#include "core/policy/policy_file.h"
#include "core/runtime/process_main.h"
#include "core/runtime/provenance.h"

using namespace apprentice;

namespace {

int Snapshot(dds::Node& node, const std::string& run, std::chrono::milliseconds timeout,
             const std::string& out) {
  dds::Reader<dds::PolicyWeights> reader(node);
  dds::Validator<dds::PolicyWeights> validator(run, {}, nullptr);
  std::optional<policy::PolicySnapshot> snap;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!snap && !TerminationRequested() && std::chrono::steady_clock::now() < deadline) {
    if (!reader.Wait(std::chrono::milliseconds(100))) continue;
    reader.TakeValid(validator, [&](const dds::PolicyWeights& w) {
      policy::PolicySnapshot s;
      s.version = w.version;
      s.algorithm = std::string(dds::GetString(w.algorithm));
      s.layout = w.layout;
      s.layout_hash = w.layout_hash;
      const auto v = dds::View(w.parameters), m = dds::View(w.obs_mean), var = dds::View(w.obs_var);
      s.values.assign(v.begin(), v.end());
      s.obs_stats.mean.assign(m.begin(), m.end());
      s.obs_stats.var.assign(var.begin(), var.end());
      s.obs_stats.count = w.obs_count;
      snap = std::move(s);
    });
  }
  if (!snap) {
    spdlog::error("no policy weights of run '{}' arrived", run);
    return 1;
  }
  policy::SavePolicySnapshot(out, *snap);
  std::printf("saved policy v%llu of run '%s' to %s\n",
              static_cast<unsigned long long>(snap->version), run.c_str(), out.c_str());
  return 0;
}

int SendControl(dds::Node& node, const std::string& run, std::chrono::milliseconds timeout,
                const std::string& command, const std::string& target) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  dds::Writer<dds::Control> writer(node);
  if (!writer.WaitForReaders(1, timeout)) {
    spdlog::error("no process of run '{}' is listening", run);
    return 1;
  }
  // Give the other readers of the run a moment to match too: until none has come for 300 ms.
  // Why not a fixed pause: under DDS Security every match waits for an authentication handshake
  // with that process, so on a loaded host the readers match one by one over seconds.
  int matched = writer.MatchedReaders();
  auto last_match = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - last_match < std::chrono::milliseconds(300) &&
         std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    if (const int now_matched = writer.MatchedReaders(); now_matched != matched) {
      matched = now_matched;
      last_match = std::chrono::steady_clock::now();
    }
  }
  dds::Control c{};
  c.command = command == "stop"     ? apprentice_msg_CONTROL_STOP
              : command == "pause"  ? apprentice_msg_CONTROL_PAUSE
              : command == "resume" ? apprentice_msg_CONTROL_RESUME
                                    : apprentice_msg_CONTROL_CHECKPOINT;
  dds::SetString(c.target, target);
  writer.Write(c);
  writer.WaitForAcks(timeout);
  std::printf("sent %s to %d process(es) of run '%s'\n", command.c_str(), writer.MatchedReaders(),
              run.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "apprentice-ctl: pause, resume, checkpoint or stop the processes of a run, save its policy, "
      "write a launch's provenance record"};
  app.require_subcommand(1);
  app.fallthrough();  // "--run x checkpoint --timeout 3": main-command options after the subcommand
  std::string run = "apprentice", target;
  uint32_t domain = 0;
  double timeout_s = 5;
  app.add_option("--run", run, "run name (DDS partition)");
  app.add_option("--domain", domain, "DDS domain id");
  app.add_option("--target", target,
                 "control commands: a role (actor, learner, replay, discriminator) or a process "
                 "id; default all");
  app.add_option("--timeout", timeout_s, "seconds to wait for the run's processes")
      ->check(CLI::NonNegativeNumber);

  runtime::CommonOptions security;  // --secure and --identity (default identity: operator)
  runtime::AddSecurityOptions(app, security);

  std::vector<CLI::App*> controls;
  for (const char* name : {"stop", "pause", "resume", "checkpoint"})
    controls.push_back(
        app.add_subcommand(name, std::string(name) + " the run's processes (or --target's)"));
  controls[3]->description("make the run's processes (or --target's) write their checkpoints now");

  std::string snapshot_out;
  CLI::App* snapshot = app.add_subcommand("snapshot", "save the newest policy weights of the run");
  snapshot->add_option("--out", snapshot_out, "the policy file to write")->required();

  runtime::CommonOptions config_options;
  std::string command_line, provenance_out;
  CLI::App* provenance = app.add_subcommand("provenance",
                                            "write a launch's provenance record (JSON): version "
                                            "and git commit, resolved config, command, "
                                            "host, CPU, BLAS, library versions, start time");
  provenance->add_option("-c,--config", config_options.config_path, "experiment config (YAML)")
      ->required();
  provenance->add_option("-s,--set", config_options.overrides,
                         "override a config field: key=value (repeatable)");
  provenance->add_option("--command", command_line,
                         "the command line of the launch, as one string");
  provenance->add_option("--out", provenance_out, "the JSON file to write")->required();

  if (auto code = runtime::ParseCommandLine(app, argc, argv)) return *code;
  return runtime::RunGuarded("ctl", security, [&] {
    if (*provenance) {
      runtime::ProvenanceInput input{config_options.config_path, config_options.overrides,
                                     runtime::LoadConfig(config_options), command_line};
      runtime::WriteProvenance(provenance_out, runtime::MakeProvenance(input));
      std::printf("wrote %s\n", provenance_out.c_str());
      return 0;
    }
    dds::Node node({domain, run, "ctl-" + std::to_string(getpid())});
    const auto timeout = std::chrono::milliseconds(static_cast<int64_t>(timeout_s * 1000));
    if (*snapshot) return Snapshot(node, run, timeout, snapshot_out);
    for (CLI::App* c : controls)
      if (*c) return SendControl(node, run, timeout, c->get_name(), target);
    throw Error(ErrorCode::kInternal, "no subcommand was parsed");
  });
}
