// apprentice-discriminator: trains POfD's discriminator D_w(s, a) on the actors' trajectories and
// the demonstrations, and publishes its versioned weights and statistics.
//   apprentice-discriminator --config configs/hopper-sparse3-pofd-ppo.yaml [--resume]
// Checkpoints (<run.dir>/checkpoints/discriminator.ckpt) periodically, on SIGTERM/SIGINT, on the
// "checkpoint" control command and at exit.
// Exit codes: 0 ok, 1 runtime failure, 2 usage or config error (bad demonstrations included).
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>

#include "core/common/error.h"
#include "core/common/logging.h"
#include "core/common/signals.h"
#include "core/dds/node.h"
#include "core/runtime/process_options.h"
#include "core/runtime/run_config_channel.h"
#include "discriminator_server/server.h"

using namespace apprentice;

int main(int argc, char** argv) {
  CLI::App app{"apprentice-discriminator: POfD discriminator server of an apprentice run"};
  runtime::CommonOptions common;
  runtime::AddCommonOptions(app, common);
  discriminator::ServerOptions options;
  double config_wait_s = 30;
  app.add_flag("--resume", options.resume, "continue from discriminator.checkpoint.path");
  app.add_option("--config-wait", config_wait_s,
                 "without --config: seconds to wait for the run config topic (needs --run)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;  // --help is 0; every usage error is 2
  }
  try {
    InitLogging("discriminator", common.log_level);
    InstallTerminationHandlers();
    Config config;
    std::unique_ptr<dds::Node> node;
    if (!common.config_path.empty()) {
      config = runtime::LoadConfig(common);
      node = std::make_unique<dds::Node>(
          dds::NodeOptions{runtime::DomainId(config), runtime::RunName(config),
                           runtime::SenderId(common, "discriminator")});
    } else {
      if (common.run_name.empty())
        throw Error(ErrorCode::kConfig, "the discriminator needs --config FILE or --run NAME");
      node = std::make_unique<dds::Node>(dds::NodeOptions{
          common.domain.value_or(0), common.run_name, runtime::SenderId(common, "discriminator")});
      auto received = runtime::WaitForRunConfig(
          *node, std::chrono::milliseconds(static_cast<int64_t>(config_wait_s * 1000)));
      if (!received)
        throw Error(ErrorCode::kTimeout, "no run config for run '" + common.run_name + "'");
      config = *received;
      runtime::ApplyCommandLine(common, config);
    }
    discriminator::RunDiscriminatorServer(*node, config, options);
    return 0;
  } catch (const Error& e) {
    spdlog::error("{}", e.what());
    return ExitCodeFor(e.code());
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
}
