#include "core/runtime/process_main.h"

#include <dlfcn.h>
#include <spdlog/spdlog.h>

#include <cstdlib>
#include <iostream>

#include "core/common/error.h"
#include "core/common/logging.h"
#include "core/common/signals.h"
#include "core/dds/security.h"
#include "core/runtime/config_check.h"
#include "core/runtime/float_environment.h"
#include "core/runtime/run_config_channel.h"
#include "core/runtime/version.h"

namespace apprentice::runtime {

std::optional<int> ParseCommandLine(CLI::App& app, int argc, char** argv) {
  if (app.get_version_ptr() == nullptr) {
    const std::string path = argc > 0 ? argv[0] : "apprentice";
    const std::string program = path.substr(path.find_last_of('/') + 1);
    app.set_version_flag("--version", program + " " + VersionString(),
                         "print the version and the git commit of this build, then exit");
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;  // app.exit prints the help or the error
  }
  return std::nullopt;
}

int LimitBlasThreads(int threads) {
  using SetThreads = void (*)(int);
  auto set = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"));
  if (set == nullptr) return 0;
  set(threads);
  return threads;
}

int BlasThreadsFor(int threads) {
  if (threads > 0) return threads;
  if (const char* env = std::getenv("OPENBLAS_NUM_THREADS")) {
    const int n = std::atoi(env);
    if (n > 0) return n;
  }
  return 1;
}

namespace {
// The DDS Security identity of a process role: the operator tools share one.
std::string IdentityOfRole(const std::string& role) {
  if (role == "ctl" || role == "monitor") return "operator";
  for (const char* r : dds::kSecurityRoles)
    if (role == r) return role;
  return "";
}
}  // namespace

int RunGuarded(const std::string& role, const CommonOptions& common,
               const std::function<int()>& body) {
  try {
    dds::SetSecurity(common.secure_dir, common.identity);
    dds::SetDefaultIdentity(IdentityOfRole(role));
    FlushDenormals();
    InitLogging(role, common.log_level);
    InstallTerminationHandlers();
    TerminateWithParent();
    const int blas = LimitBlasThreads(BlasThreadsFor(common.blas_threads));
    spdlog::debug("BLAS threads: {}",
                  blas > 0 ? std::to_string(blas) : "not OpenBLAS, left as they are");
    return body();
  } catch (const Error& e) {
    spdlog::error("{}", e.what());
    return ExitCodeFor(e.code());
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
}

void CheckProcessConfig(const Config& config, const ConfigReaders& readers) {
  ReadDdsTrust(config);  // every process: the clock skew bound of header validation
  readers.read(config);
  RejectUnknownSections(config);
  RejectUnreadKeys(config, readers.sections);
}

std::optional<int> AnswerConfigQuery(const CommonOptions& common, const ConfigReaders& readers) {
  if (!common.plan && !common.describe_config) return std::nullopt;
  if (common.config_path.empty())
    throw Error(ErrorCode::kConfig, "--plan and --describe-config need --config FILE");
  const Config config = LoadConfig(common);
  if (common.describe_config) {
    readers.read(config);
    std::cout << DescribeKeys(config.key_log(), readers.sections);
    return 0;
  }
  CheckProcessConfig(config, readers);
  std::cout << "config=ok\n";
  return 0;
}

JoinedRun JoinRun(const CommonOptions& common, const std::string& role,
                  std::chrono::milliseconds config_timeout) {
  JoinedRun run;
  if (!common.config_path.empty()) {
    run.config = LoadConfig(common);
    run.node = std::make_unique<dds::Node>(
        dds::NodeOptions{DomainId(run.config), RunName(run.config), SenderId(common, role)});
    return run;
  }
  if (common.run_name.empty())
    throw Error(ErrorCode::kConfig,
                "the " + role + " needs --config FILE, or --run NAME to read the run config topic");
  run.node = std::make_unique<dds::Node>(
      dds::NodeOptions{common.domain.value_or(0), common.run_name, SenderId(common, role)});
  spdlog::info("waiting up to {:.0f} s for the run config of '{}'", config_timeout.count() / 1000.0,
               common.run_name);
  std::optional<Config> received = WaitForRunConfig(*run.node, config_timeout);
  if (!received)
    throw Error(ErrorCode::kTimeout, "no run config for run '" + common.run_name + "' arrived");
  run.config = std::move(*received);
  ApplyCommandLine(common, run.config);
  return run;
}

}  // namespace apprentice::runtime
