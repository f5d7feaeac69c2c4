// apprentice-learner: trains the run's policy from replay samples and publishes its weights.
//   apprentice-learner --config configs/hopper-sparse3-ddpgfd.yaml [--resume] [--set
//   learner.batch_size=128]
// It also publishes the run config (so remote actors need only --run), learner stats each
// second and checkpoints (<run.dir>/checkpoints/learner.ckpt) periodically, on SIGTERM/SIGINT,
// on the "checkpoint" control command and at exit.
// --plan checks the config (the shared sections and learner.*) and prints what must run beside
// it and the run's budget (the launcher uses it); --describe-config prints the keys it reads.
// Exit codes: 0 ok, 1 runtime failure, 2 usage or config error.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>

#include "core/common/error.h"
#include "core/runtime/config_check.h"
#include "core/runtime/process_main.h"
#include "learner/learner.h"

using namespace apprentice;

int main(int argc, char** argv) {
  CLI::App app{
      "apprentice-learner: DDPGfD / DDPG / TD3 and POfD / PPO / TRPO / GAIL / BC learner of an "
      "apprentice run"};
  runtime::CommonOptions common;
  runtime::AddCommonOptions(app, common);
  learner::LearnerOptions options;
  app.add_flag(
      "--resume", options.resume,
      "continue from learner.checkpoint.path (weights, optimisers, counters, policy version)");
  if (auto code = runtime::ParseCommandLine(app, argc, argv)) return *code;
  return runtime::RunGuarded("learner", common, [&] {
    if (common.config_path.empty())
      throw Error(ErrorCode::kConfig, "the learner needs --config FILE");
    const Config config = runtime::LoadConfig(common);
    if (common.describe_config) {
      const learner::LearnerPlan p = learner::PlanLearner(config);
      std::cout << runtime::DescribeKeys(config.key_log(), p.sections);
      return 0;
    }
    const learner::LearnerPlan p = learner::CheckLearnerConfig(config);
    if (common.plan) {
      std::printf(
          "algorithm=%s\ndiscriminator=%d\nrun.name=%s\nbudget.env_steps=%llu\nbudget.wall_s=%g\n",
          p.algorithm.c_str(), p.needs_discriminator_process ? 1 : 0, p.shared.run_name.c_str(),
          static_cast<unsigned long long>(p.shared.budget_env_steps), p.shared.budget_wall_s);
      std::printf("budget.target.metric=%s\nbudget.target.value=%.17g\nbudget.target.rounds=%d\n",
                  p.shared.target_metric.c_str(), p.shared.target_value, p.shared.target_rounds);
      std::printf("demos.path=%s\ndemos.episodes=%d\n", p.shared.demos_path.c_str(),
                  p.shared.demo_episodes);
      return 0;
    }
    options.allow_fresh = common.allow_fresh;
    dds::Node node({runtime::DomainId(config), runtime::RunName(config),
                    runtime::SenderId(common, "learner")});
    runtime::WarnIfUntrusted(node.sender_id(), runtime::ReadDdsTrust(config).learner_id, "learner",
                             "dds.learner_id",
                             "actors will ignore its weights and the replay server its sample "
                             "requests");
    learner::RunLearner(node, config, options);
    return 0;
  });
}
