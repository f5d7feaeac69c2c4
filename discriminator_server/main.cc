// apprentice-discriminator: trains POfD's discriminator D_w(s, a) on the actors' trajectories and
// the demonstrations, and publishes its versioned weights and statistics.
//   apprentice-discriminator --config configs/hopper-sparse3-pofd-ppo.yaml [--resume]
// Checkpoints (<run.dir>/checkpoints/discriminator.ckpt) periodically, on SIGTERM/SIGINT, on the
// "checkpoint" control command and at exit.
// Exit codes: 0 ok, 1 runtime failure, 2 usage or config error (bad demonstrations included).
#include <CLI/CLI.hpp>

#include "core/discriminator/settings.h"
#include "core/runtime/process_main.h"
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
  if (auto code = runtime::ParseCommandLine(app, argc, argv)) return *code;
  const runtime::ConfigReaders readers{
      {"discriminator"}, [](const Config& c) { discriminator::ReadDiscriminatorSettings(c); }};
  return runtime::RunGuarded("discriminator", common, [&] {
    if (auto code = runtime::AnswerConfigQuery(common, readers)) return *code;
    runtime::JoinedRun run =
        runtime::JoinRun(common, "discriminator",
                         std::chrono::milliseconds(static_cast<int64_t>(config_wait_s * 1000)));
    runtime::CheckProcessConfig(run.config, readers);
    options.allow_fresh = common.allow_fresh;
    discriminator::RunDiscriminatorServer(*run.node, run.config, options);
    return 0;
  });
}
