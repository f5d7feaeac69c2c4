// apprentice-actor: rollout process (or, with --eval, the evaluator). With --config it reads the
// experiment file; without, it waits for the run config topic of --run, so a remote host needs
// only the run name and a DDS profile. Exit codes: 0 ok, 1 runtime failure (no run config
// included), 2 usage/config.
#include <sched.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>

#include "actor/actor.h"
#include "actor/actor_settings.h"
#include "actor/evaluator.h"
#include "core/envs/registry.h"
#include "core/policy/policy_config.h"
#include "core/runtime/process_main.h"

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
  app.add_option("--index", identity.index, "this actor's number among the run's actors")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--num-actors", identity.count, "how many actors the run has (spreads the noise)")
      ->check(CLI::PositiveNumber);
  app.add_option("--cpu", cpu, "pin this process to one CPU core");
  app.add_flag("--eval", eval, "evaluation mode: mean action, no noise, episode returns only");
  app.add_option("--max-steps", max_steps, "stop after this many env steps (0: no limit)");
  app.add_option("--config-timeout", config_timeout, "seconds to wait for the run config topic");
  app.add_option("--counters", identity.counters_path,
                 "file that keeps this actor's step counters beyond its process (e.g. "
                 "runs/NAME/checkpoints/actor-0.counters)");
  app.add_flag("--resume", identity.resume_counters,
               "go on counting from --counters (a restarted actor)");
  if (auto code = runtime::ParseCommandLine(app, argc, argv)) return *code;

  const std::string role = eval ? "evaluator" : "actor";
  const runtime::ConfigReaders readers{{"actor", "evaluator"}, [](const Config& c) {
                                         const actor::ActorSettings s = actor::ReadActorSettings(c);
                                         policy::ReadPolicyConfig(
                                             c, envs::MakeEnv(s.task, s.task_config)->spec());
                                       }};
  return runtime::RunGuarded(role, common, [&] {
    if (auto code = runtime::AnswerConfigQuery(common, readers)) return *code;
    if (cpu >= 0) {
      cpu_set_t set;
      CPU_ZERO(&set);
      CPU_SET(cpu, &set);
      if (sched_setaffinity(0, sizeof set, &set) != 0) spdlog::warn("cannot pin to CPU {}", cpu);
    }
    runtime::JoinedRun run = runtime::JoinRun(
        common, role, std::chrono::milliseconds(static_cast<int64_t>(config_timeout * 1000)));
    runtime::CheckProcessConfig(run.config, readers);
    if (eval) {
      actor::Evaluator evaluator(*run.node, run.config);
      evaluator.Run();
    } else {
      actor::Actor actor(*run.node, run.config, identity);
      actor.Run(max_steps);
    }
    return 0;
  });
}
