// apprentice-learner: trains the run's policy from replay samples and publishes its weights.
//   apprentice-learner --config configs/hopper-sparse3-ddpgfd.yaml [--resume] [--set learner.batch_size=128]
// It also publishes the run config (so remote actors need only --run), learner stats each
// second and checkpoints (<run.dir>/checkpoints/learner.ckpt) periodically, on SIGTERM/SIGINT,
// on the "checkpoint" control command and at exit.
// --plan checks the config and prints what must run beside it (the launcher uses it).
// Exit codes: 0 ok, 1 runtime failure, 2 usage or config error.
#include <CLI/CLI.hpp>

#include <cstdio>

#include "core/common/error.h"
#include "core/runtime/process_main.h"
#include "learner/learner.h"

using namespace apprentice;

int main(int argc, char** argv) {
  CLI::App app{"apprentice-learner: DDPGfD / DDPG / TD3 and POfD / PPO / TRPO / GAIL / BC learner of an apprentice run"};
  runtime::CommonOptions common;
  runtime::AddCommonOptions(app, common);
  learner::LearnerOptions options;
  app.add_flag("--resume", options.resume,
               "continue from learner.checkpoint.path (weights, optimisers, counters, policy version)");
  bool plan = false;
  app.add_flag("--plan", plan,
               "check the config and print what a launcher must start beside this learner "
               "(algorithm=..., discriminator=0|1), then exit");
  if (auto code = runtime::ParseCommandLine(app, argc, argv)) return *code;
  return runtime::RunGuarded("learner", common, [&] {
    if (common.config_path.empty()) throw Error(ErrorCode::kConfig, "the learner needs --config FILE");
    const Config config = runtime::LoadConfig(common);
    if (plan) {
      const learner::LearnerPlan p = learner::PlanLearner(config);
      std::printf("algorithm=%s\ndiscriminator=%d\n", p.algorithm.c_str(), p.needs_discriminator_process ? 1 : 0);
      return 0;
    }
    dds::Node node({runtime::DomainId(config), runtime::RunName(config), runtime::SenderId(common, "learner")});
    learner::RunLearner(node, config, options);
    return 0;
  });
}
