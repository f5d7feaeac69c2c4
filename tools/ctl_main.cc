// apprentice-ctl: send a control command to the processes of a run.
//   apprentice-ctl --run NAME stop|pause|resume|checkpoint [--target ROLE_OR_ID]
//   apprentice-ctl --run NAME snapshot --out FILE   save the newest policy weights of the run
// Exit codes: 0 delivered (or saved), 1 no process of the run answered in time, 2 usage.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <optional>
#include <thread>

#include <CLI/CLI.hpp>

#include "core/common/error.h"
#include "core/dds/node.h"
#include "core/dds/sequence.h"
#include "core/dds/reader.h"
#include "core/dds/writer.h"
#include "core/policy/policy_file.h"

using namespace apprentice;

int main(int argc, char** argv) {
  CLI::App app{"apprentice-ctl: pause, resume, checkpoint or stop the processes of a run"};
  std::string run = "apprentice", command, target;
  uint32_t domain = 0;
  double timeout_s = 5;
  std::string out;
  app.add_option("command", command, "stop, pause, resume, checkpoint or snapshot")
      ->required()
      ->check(CLI::IsMember({"stop", "pause", "resume", "checkpoint", "snapshot"}));
  app.add_option("--out", out, "snapshot: the policy file to write");
  app.add_option("--run", run, "run name (DDS partition)");
  app.add_option("--domain", domain, "DDS domain id");
  app.add_option("--target", target, "a role (actor, learner, replay, discriminator) or a process id; default all");
  app.add_option("--timeout", timeout_s, "seconds to wait for the run's processes");
  CLI11_PARSE(app, argc, argv);
  try {
    dds::Node node({domain, run, "ctl-" + std::to_string(getpid())});
    const auto timeout = std::chrono::milliseconds(static_cast<int64_t>(timeout_s * 1000));
    if (command == "snapshot") {
      if (out.empty()) throw Error(ErrorCode::kInvalidArgument, "snapshot needs --out FILE");
      dds::Reader<dds::PolicyWeights> reader(node);
      dds::Validator<dds::PolicyWeights> validator(run, {}, nullptr);
      std::optional<policy::PolicySnapshot> snap;
      const auto deadline = std::chrono::steady_clock::now() + timeout;
      while (!snap && std::chrono::steady_clock::now() < deadline) {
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
        std::fprintf(stderr, "apprentice-ctl: no policy weights of run '%s' arrived\n", run.c_str());
        return 1;
      }
      policy::SavePolicySnapshot(out, *snap);
      std::printf("saved policy v%llu of run '%s' to %s\n", static_cast<unsigned long long>(snap->version),
                  run.c_str(), out.c_str());
      return 0;
    }
    dds::Writer<dds::Control> writer(node);
    if (!writer.WaitForReaders(1, timeout)) {
      std::fprintf(stderr, "apprentice-ctl: no process of run '%s' is listening\n", run.c_str());
      return 1;
    }
    // Give the other readers of the run a moment to match too.
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    dds::Control c{};
    c.command = command == "stop"    ? apprentice_msg_CONTROL_STOP
                : command == "pause" ? apprentice_msg_CONTROL_PAUSE
                : command == "resume" ? apprentice_msg_CONTROL_RESUME
                                      : apprentice_msg_CONTROL_CHECKPOINT;
    dds::SetString(c.target, target);
    writer.Write(c);
    writer.WaitForAcks(timeout);
    std::printf("sent %s to %d process(es) of run '%s'\n", command.c_str(), writer.MatchedReaders(), run.c_str());
    return 0;
  } catch (const Error& e) {
    std::fprintf(stderr, "apprentice-ctl: %s\n", e.what());
    return ExitCodeFor(e.code());
  }
}
