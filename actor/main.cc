// apprentice-actor: rollout process (or, with --eval, the evaluator). With --config it reads the
// experiment file; without, it waits for the run config topic of --run, so a remote host needs
// only the run name and a DDS profile. Exit codes: 0 ok, 1 runtime failure, 2 usage/config.
#include <sched.h>

#include <cstdio>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "actor/actor.h"
#include "actor/evaluator.h"
#include "core/common/error.h"
#include "core/common/logging.h"
#include "core/common/signals.h"
#include "core/runtime/process_options.h"
#include "core/runtime/run_config_channel.h"

using namespace apprentice;

int main(int argc, char** argv) {
  CLI::App app{"apprentice-actor: MuJoCo rollouts for an apprentice run"};
  runtime::CommonOptions common;
  runtime::AddCommonOptions(app, common);
  actor::ActorIdentity identity;
  int cpu = -1;
  bool eval = false;
  uint64_t max_steps = 0;
  double config_timeout = 60;
  app.add_option("--index", identity.index, "this actor's number among the run's actors")->check(CLI::NonNegativeNumber);
  app.add_option("--num-actors", identity.count, "how many actors the run has (spreads the noise)")->check(CLI::PositiveNumber);
  app.add_option("--cpu", cpu, "pin this process to one CPU core");
  app.add_flag("--eval", eval, "evaluation mode: mean action, no noise, episode returns only");
  app.add_option("--max-steps", max_steps, "stop after this many env steps (0: no limit)");
  app.add_option("--config-timeout", config_timeout, "seconds to wait for the run config topic");
  CLI11_PARSE(app, argc, argv);

  const std::string role = eval ? "evaluator" : "actor";
  try {
    InitLogging(role, common.log_level);
    InstallTerminationHandlers();
    if (cpu >= 0) {
      cpu_set_t set;
      CPU_ZERO(&set);
      CPU_SET(cpu, &set);
      if (sched_setaffinity(0, sizeof set, &set) != 0) spdlog::warn("cannot pin to CPU {}", cpu);
    }
    std::optional<Config> config;
    std::unique_ptr<dds::Node> node;
    if (!common.config_path.empty()) {
      config = runtime::LoadConfig(common);
      node = std::make_unique<dds::Node>(dds::NodeOptions{runtime::DomainId(*config), runtime::RunName(*config),
                                                          runtime::SenderId(common, role)});
    } else {
      if (common.run_name.empty()) throw Error(ErrorCode::kConfig, "give --config FILE, or --run NAME to read the run config topic");
      node = std::make_unique<dds::Node>(dds::NodeOptions{common.domain.value_or(0), common.run_name,
                                                          runtime::SenderId(common, role)});
      spdlog::info("waiting up to {:.0f} s for the run config of '{}'", config_timeout, common.run_name);
      config = runtime::WaitForRunConfig(*node, std::chrono::milliseconds(static_cast<int64_t>(config_timeout * 1000)));
      if (!config) {
        spdlog::error("no run config for run '{}' arrived", common.run_name);
        return 1;
      }
      runtime::ApplyCommandLine(common, *config);
    }
    if (eval) {
      actor::Evaluator evaluator(*node, *config);
      evaluator.Run();
    } else {
      actor::Actor actor(*node, *config, identity);
      actor.Run(max_steps);
    }
    return 0;
  } catch (const Error& e) {
    spdlog::error("{}", e.what());
    return ExitCodeFor(e.code());
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
}
