#include "core/runtime/process_options.h"

#include <unistd.h>

#include "core/common/error.h"

namespace apprentice::runtime {

void AddSecurityOptions(CLI::App& app, CommonOptions& options) {
  app.add_option(
      "--secure", options.secure_dir,
      "DDS Security with the run's certificates in DIR (scripts/make_certs.sh RUN_DIR makes "
      "RUN_DIR/certs; default: $APPRENTICE_DDS_SECURITY, else off)");
  app.add_option("--identity", options.identity,
                 "with --secure: the role whose certificate this process presents (default: "
                 "$APPRENTICE_DDS_IDENTITY, else this process's role)");
}

void AddCommonOptions(CLI::App& app, CommonOptions& options) {
  app.add_option("-c,--config", options.config_path, "experiment config (YAML)");
  app.add_option("-s,--set", options.overrides, "override a config field: key=value (repeatable)");
  app.add_option("--run", options.run_name, "run name (DDS partition); overrides run.name");
  app.add_option("--domain", options.domain, "DDS domain id; overrides dds.domain");
  app.add_option("--id", options.id, "this process's id within the run (default: role-pid)");
  app.add_option("--log-level", options.log_level, "trace, debug, info, warn or error");
  app.add_option("--blas-threads", options.blas_threads,
                 "OpenBLAS threads (default: $OPENBLAS_NUM_THREADS, else 1: the run's processes "
                 "share the cores)")
      ->check(CLI::NonNegativeNumber);
  app.add_flag("--plan", options.plan,
               "check the config with every settings reader of this process (unknown or misspelt "
               "fields are errors), print what it resolves, and exit");
  app.add_flag("--allow-fresh", options.allow_fresh,
               "with --resume: start fresh (warning) when the checkpoint is missing or unreadable, "
               "instead of exit 2");
  app.add_flag("--describe-config", options.describe_config,
               "print the config keys this process reads (type, default, range, meaning) and exit");
  AddSecurityOptions(app, options);
}

void ApplyCommandLine(const CommonOptions& options, Config& config) {
  for (const auto& o : options.overrides) config.ApplyOverride(o);
  if (!options.run_name.empty()) config.ApplyOverride("run.name=" + options.run_name);
  if (options.domain) config.ApplyOverride("dds.domain=" + std::to_string(*options.domain));
}

Config LoadConfig(const CommonOptions& options) {
  Config config = options.config_path.empty() ? Config::FromString("", "<command line>")
                                              : Config::LoadFile(options.config_path);
  ApplyCommandLine(options, config);
  return config;
}

std::string RunName(const Config& config) {
  const auto name = config.Get<std::string>("run.name");
  if (name.empty() || name.size() > 63)
    throw Error(ErrorCode::kConfig,
                config.source() + ": field 'run.name': must have 1 to 63 characters");
  return name;
}

uint32_t DomainId(const Config& config) {
  const int domain = config.Get<int>("dds.domain", 0);
  if (domain < 0 || domain > 231)
    throw Error(
        ErrorCode::kConfig,
        config.source() + ": field 'dds.domain': must be in [0, 231] (a run also uses domain + 1)");
  return static_cast<uint32_t>(domain);
}

std::string SenderId(const CommonOptions& options, const std::string& role) {
  return options.id.empty() ? role + "-" + std::to_string(getpid()) : options.id;
}

}  // namespace apprentice::runtime
