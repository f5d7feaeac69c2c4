// apprentice-pofd-learner: the on-policy learners (pofd-ppo, pofd-trpo, ppo, trpo, gail, bc) as a
// process of their own, until apprentice-learner dispatches to RunOnPolicyLearner itself.
//   apprentice-pofd-learner --config configs/cartpole-sparse2-pofd-ppo.yaml [--resume]
// Exit codes: 0 ok, 1 runtime failure, 2 usage or config error.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>

#include "core/common/error.h"
#include "core/common/logging.h"
#include "core/common/signals.h"
#include "core/dds/node.h"
#include "core/runtime/process_options.h"
#include "learner/pofd/on_policy_learner.h"

using namespace apprentice;

int main(int argc, char** argv) {
  CLI::App app{
      "apprentice-pofd-learner: POfD / PPO / TRPO / GAIL / BC learner of an apprentice run"};
  runtime::CommonOptions common;
  runtime::AddCommonOptions(app, common);
  bool resume = false;
  app.add_flag("--resume", resume,
               "continue from learner.checkpoint.path (networks, optimisers, normaliser, version)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;  // --help is 0; every usage error is 2
  }
  try {
    InitLogging("learner", common.log_level);
    InstallTerminationHandlers();
    if (common.config_path.empty())
      throw Error(ErrorCode::kConfig, "the learner needs --config FILE");
    const Config config = runtime::LoadConfig(common);
    dds::Node node({runtime::DomainId(config), runtime::RunName(config),
                    runtime::SenderId(common, "learner")});
    learner::pofd::RunOnPolicyLearner(node, config, resume);
    return 0;
  } catch (const Error& e) {
    spdlog::error("{}", e.what());
    return ExitCodeFor(e.code());
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
}
