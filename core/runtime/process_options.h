// Command-line options every apprentice process shares, and how they become a Config.
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/common/config.h"

namespace apprentice::runtime {

struct CommonOptions {
  std::string config_path;             // empty: take the config from the run config topic
  std::vector<std::string> overrides;  // "key=value", applied after the file
  std::string run_name;                // overrides run.name
  std::optional<uint32_t> domain;      // overrides dds.domain
  std::string id;                      // this process's sender id; default "<role>-<pid>"
  std::string log_level = "info";
  // OpenBLAS threads of this process; 0: $OPENBLAS_NUM_THREADS when set, else 1 (see
  // process_main.h: LimitBlasThreads).
  int blas_threads = 0;
  // --plan: run every settings reader of this process on the config, reject unknown fields
  // (exit 2), print what was resolved, and exit without joining the run.
  bool plan = false;
  // --describe-config: print the keys this process reads (type, default, range, meaning).
  bool describe_config = false;
  // With --resume: a missing (or unreadable) checkpoint starts this process fresh with a warning
  // instead of exit 2 (core/runtime/resume.h).
  bool allow_fresh = false;
  // --secure DIR / --identity ROLE: DDS Security with the run's certificates (core/dds/security.h);
  // empty: $APPRENTICE_DDS_SECURITY / $APPRENTICE_DDS_IDENTITY, else off / the process's role.
  std::string secure_dir;
  std::string identity;
};

// Adds --config, --set, --run, --domain, --id, --log-level, --blas-threads, --plan,
// --describe-config and the security options to app.
void AddCommonOptions(CLI::App& app, CommonOptions& options);
// Adds --secure and --identity only (for the tools that take no config).
void AddSecurityOptions(CLI::App& app, CommonOptions& options);

// The config file with overrides and --run/--domain applied. Throws Error(kConfig).
Config LoadConfig(const CommonOptions& options);

// Applies --set, --run and --domain to a config obtained elsewhere (e.g. the run config topic).
void ApplyCommandLine(const CommonOptions& options, Config& config);

// run.name (required, 1..63 characters) and dds.domain (default 0) of a config.
std::string RunName(const Config& config);
uint32_t DomainId(const Config& config);

// options.id, or "<role>-<pid>" when empty.
std::string SenderId(const CommonOptions& options, const std::string& role);

}  // namespace apprentice::runtime
