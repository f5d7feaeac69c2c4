// What the main() of every apprentice process does the same way: the command line's exit codes,
// logging and signal handlers, the exit code of what the body throws, and joining a run either
// from a config file or from the run config topic.
#pragma once

#include <CLI/CLI.hpp>
#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/common/config.h"
#include "core/dds/node.h"
#include "core/runtime/process_options.h"

namespace apprentice::runtime {

// Parses argv into app. nullopt: go on; otherwise the exit code to return at once (0 after
// --help or --version, 2 for every usage error, subcommands' included, whatever CLI11's own code
// for it would be). Adds --version ("apprentice-learner 0.1.0 (git 270a06e, dirty)", the name
// from argv[0]; see version.h) unless app has a version flag already.
std::optional<int> ParseCommandLine(CLI::App& app, int argc, char** argv);

// Sets the BLAS library's thread count when it is OpenBLAS (looked up at run time, so any BLAS
// links); returns the count set, or 0 when the library has no such call. Why 1 by default:
// between calls OpenBLAS's worker threads spin on sched_yield, so with the small matrices of
// these networks a second thread makes no update faster and takes a whole core from the actors
// and the replay server (measured: a 2-thread learner used 2 cores, 93 % of it in sched_yield).
int LimitBlasThreads(int threads);
// threads > 0, else $OPENBLAS_NUM_THREADS when set, else 1.
int BlasThreadsFor(int threads);

// Applies the security options (--secure, --identity; the default identity is the role's, the
// operator's for "ctl" and "monitor"), flushes denormals (float_environment.h: in this thread and
// the BLAS workers), starts logging as `role` at common.log_level, installs the SIGINT/SIGTERM
// handlers, limits BLAS threads (common.blas_threads, see LimitBlasThreads), runs body and returns
// its exit code. What body throws is logged and mapped: apprentice::Error to ExitCodeFor (2 for
// config, usage and data-file errors), anything else to 1.
int RunGuarded(const std::string& role, const CommonOptions& common,
               const std::function<int()>& body);

// A process's settings readers (everything it reads from the config at start) and the
// sections it owns: CheckProcessConfig runs the readers and rejects every unread field of those
// sections (Error(kConfig) naming the field, the file and the closest valid key).
struct ConfigReaders {
  std::vector<std::string> sections;
  std::function<void(const Config&)> read;
};
void CheckProcessConfig(const Config& config, const ConfigReaders& readers);

// --plan / --describe-config: nullopt when neither was given; otherwise loads --config, checks
// it (plan: prints "config=ok" and exits 0) or prints the keys of the sections (describe), and
// returns the exit code. Config errors throw, for RunGuarded to map to 2.
std::optional<int> AnswerConfigQuery(const CommonOptions& common, const ConfigReaders& readers);

// A process's view of its run: the config and a DDS node on the run's partition.
struct JoinedRun {
  Config config;
  std::unique_ptr<dds::Node> node;
};

// With --config: that file with the command line's overrides, and a node on its run. Without:
// a node on --run's partition that waits up to config_timeout for the run config topic (so a
// remote host needs only the run name and a DDS profile); the command line then applies on top.
// Throws Error(kConfig) when neither --config nor --run is given, Error(kTimeout) when no run
// config arrives.
JoinedRun JoinRun(const CommonOptions& common, const std::string& role,
                  std::chrono::milliseconds config_timeout);

}  // namespace apprentice::runtime
