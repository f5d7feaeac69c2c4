// apprentice-learner: trains the run's policy from replay samples and publishes its weights.
//   apprentice-learner --config configs/hopper-sparse3-ddpgfd.yaml [--resume] [--set learner.batch_size=128]
// It also publishes the run config (so remote actors need only --run), learner stats each
// second and checkpoints (<run.dir>/checkpoints/learner.ckpt) periodically, on SIGTERM/SIGINT,
// on the "checkpoint" control command and at exit.
// Exit codes: 0 ok, 1 runtime failure, 2 usage or config error.
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "core/common/error.h"
#include "core/common/logging.h"
#include "core/common/signals.h"
#include "core/dds/node.h"
#include "core/runtime/process_options.h"
#include "learner/learner.h"

using namespace apprentice;

int main(int argc, char** argv) {
  CLI::App app{"apprentice-learner: DDPGfD / DDPG / TD3 learner of an apprentice run"};
  runtime::CommonOptions common;
  runtime::AddCommonOptions(app, common);
  learner::LearnerOptions options;
  app.add_flag("--resume", options.resume,
               "continue from learner.checkpoint.path (weights, optimisers, counters, policy version)");
  CLI11_PARSE(app, argc, argv);
  try {
    InitLogging("learner", common.log_level);
    InstallTerminationHandlers();
    if (common.config_path.empty()) throw Error(ErrorCode::kConfig, "the learner needs --config FILE");
    const Config config = runtime::LoadConfig(common);
    dds::Node node({runtime::DomainId(config), runtime::RunName(config), runtime::SenderId(common, "learner")});
    learner::RunLearner(node, config, options);
    return 0;
  } catch (const Error& e) {
    spdlog::error("{}", e.what());
    return ExitCodeFor(e.code());
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
}
