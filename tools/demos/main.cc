// apprentice-demos: make, inspect and combine demonstration datasets (HDF5, D4RL layout).
//   apprentice-demos record --task T --policy SNAPSHOT --episodes N --out F.h5
//                           [--config RUN.yaml] [--action-noise σ] [--truncate-steps K] [--seed S]
//   apprentice-demos script --task T --episodes N --out F.h5 [--noise σ] [--truncate-steps K]
//   apprentice-demos info F.h5
//   apprentice-demos merge A.h5 B.h5 ... --out F.h5
// Ctrl-C (SIGINT/SIGTERM) stops record and script between steps without writing anything (exit 1).
// Exit codes: 0 ok, 1 runtime failure (I/O, ...), 2 usage or bad input (bad file, config, task).
#include <cstdio>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "core/common/config.h"
#include "core/common/error.h"
#include "core/common/signals.h"
#include "core/demos/reader.h"
#include "core/demos/writer.h"
#include "core/envs/registry.h"
#include "core/policy/policy_file.h"
#include "core/runtime/process_main.h"
#include "core/runtime/process_options.h"
#include "tools/demos/dataset_tools.h"
#include "tools/demos/demonstrator.h"
#include "tools/demos/sources.h"

using namespace apprentice;

namespace {

struct EpisodeArgs {
  std::string task;
  runtime::CommonOptions config;  // --config and --set only
  int episodes = 1;
  std::string out;
  uint64_t seed = 1;
  double noise = 0.0;
  int truncate_steps = 0;
};

void AddEpisodeOptions(CLI::App* cmd, EpisodeArgs& a, const char* noise_flag) {
  cmd->add_option("--task", a.task, "task name (core/envs/registry.h); default: task.name of --config");
  cmd->add_option("--config", a.config.config_path,
                  "run config YAML (task overrides; for record also policy.*)");
  cmd->add_option("--set", a.config.overrides,
                  "config override key=value (e.g. task.max_episode_steps=200)");
  cmd->add_option("--episodes", a.episodes, "number of episodes")->check(CLI::PositiveNumber);
  cmd->add_option("--out", a.out, "output HDF5 file")->required();
  cmd->add_option("--seed", a.seed, "episode j is reset with seed + j; the noise is seeded from it too");
  cmd->add_option(noise_flag, a.noise, "Gaussian action noise σ, in units of half the action range")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--truncate-steps", a.truncate_steps, "cut every episode after K steps (0: never)")
      ->check(CLI::NonNegativeNumber);
}

Config LoadConfig(EpisodeArgs& a) {
  Config config = runtime::LoadConfig(a.config);
  if (a.task.empty()) a.task = config.Get<std::string>("task.name", "");
  if (a.task.empty()) throw Error(ErrorCode::kInvalidArgument, "no task: pass --task or a --config with task.name");
  return config;
}

demo_tools::RecordOptions Options(const EpisodeArgs& a) {
  demo_tools::RecordOptions o;
  o.episodes = a.episodes;
  o.seed = a.seed;
  o.action_noise = a.noise;
  o.truncate_steps = a.truncate_steps;
  o.on_episode = [n = a.episodes](int e, const demo_tools::EpisodeSummary& s) {
    std::printf("episode %d/%d: %d steps, dense return %.2f, sparse return %.2f%s%s\n", e + 1, n, s.steps,
                s.dense_return, s.sparse_return, s.terminated ? ", terminated" : ", truncated",
                s.success ? ", success" : "");
    std::fflush(stdout);
  };
  o.stop_requested = TerminationRequested;
  return o;
}

std::string Describe(const std::string& base, const EpisodeArgs& a) {
  std::string s = base;
  if (a.noise > 0) s += "+noise" + std::to_string(a.noise).substr(0, 5);
  if (a.truncate_steps > 0) s += "+truncate" + std::to_string(a.truncate_steps);
  s += "+seed" + std::to_string(a.seed);
  return s;
}

int Finish(const EpisodeArgs& a, const demos::DemoDataset& data) {
  if (TerminationRequested()) {
    spdlog::error("interrupted (signal {}) after {} of {} episodes: {} not written",
                  TerminationSignal(), data.episode_returns.size(), a.episodes, a.out);
    return 1;
  }
  demos::WriteDataset(a.out, data);
  double sum = 0;
  for (double r : data.episode_returns) sum += r;
  std::printf("wrote %s: %zu episodes, %zu steps, mean dense return %.2f\n", a.out.c_str(),
              data.episode_returns.size(), data.size(), sum / data.episode_returns.size());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"apprentice-demos: record, script, inspect and merge demonstration datasets (HDF5, D4RL layout)"};
  app.require_subcommand(1);

  EpisodeArgs rec;
  std::string policy_path;
  CLI::App* record = app.add_subcommand("record", "record episodes of a policy snapshot (deterministic mean action + noise)");
  AddEpisodeOptions(record, rec, "--action-noise");
  record->add_option("--policy", policy_path, "policy snapshot file (apprentice-ctl snapshot --out)")
      ->required()
      ->check(CLI::ExistingFile);

  EpisodeArgs scr;
  demo_tools::ShootingOptions shooting;
  CLI::App* script = app.add_subcommand("script", "record episodes of the task's scripted demonstrator");
  AddEpisodeOptions(script, scr, "--noise");
  script->add_option("--horizon", shooting.horizon, "shooting MPC: control horizon in steps (0: task default)");
  script->add_option("--iterations", shooting.max_iterations, "shooting MPC: Ceres iterations per step");

  std::string info_path;
  CLI::App* info = app.add_subcommand("info", "episodes, steps, dense and sparse returns, dims, task, source");
  info->add_option("file", info_path, "HDF5 dataset")->required();

  std::vector<std::string> merge_inputs;
  std::string merge_out;
  demo_tools::MergeOptions merge_options;
  CLI::App* merge = app.add_subcommand("merge", "concatenate datasets of the same dimensions");
  merge->add_option("inputs", merge_inputs, "input HDF5 files")->required();
  merge->add_option("--out", merge_out, "output HDF5 file")->required();
  merge->add_flag("--allow-mixed-tasks", merge_options.allow_mixed_tasks, "merge files of different tasks");

  if (auto code = runtime::ParseCommandLine(app, argc, argv)) return *code;
  return runtime::RunGuarded("demos", runtime::CommonOptions{}, [&] {
    if (*record) {
      const Config config = LoadConfig(rec);
      auto env = envs::MakeEnv(rec.task, config.Section("task"));
      const policy::PolicySnapshot snapshot = policy::LoadPolicySnapshot(policy_path);
      demo_tools::PolicyDemonstrator demo(snapshot, config, env->spec());
      std::printf("recording %d episodes of %s from %s (policy v%llu)\n", rec.episodes, rec.task.c_str(),
                  policy_path.c_str(), static_cast<unsigned long long>(snapshot.version));
      const auto data = demo_tools::Record(
          *env, demo, Options(rec),
          Describe("policy:" + policy_path + "@v" + std::to_string(snapshot.version), rec));
      return Finish(rec, data);
    }
    if (*script) {
      const Config config = LoadConfig(scr);
      auto env = envs::MakeEnv(scr.task, config.Section("task"));
      std::string name;
      auto demo = demo_tools::MakeScriptedDemonstrator(*env, shooting, &name);
      std::printf("scripting %d episodes of %s with %s\n", scr.episodes, scr.task.c_str(), name.c_str());
      const auto data = demo_tools::Record(*env, *demo, Options(scr), Describe("scripted:" + name, scr));
      return Finish(scr, data);
    }
    if (*info) {
      std::fputs(demo_tools::FormatInfo(info_path, demos::ReadDataset(info_path)).c_str(), stdout);
      return 0;
    }
    if (*merge) {
      const auto data = demo_tools::MergeFiles(merge_inputs, merge_options);
      demos::WriteDataset(merge_out, data);
      std::printf("wrote %s: %zu files, %zu episodes, %zu steps\n", merge_out.c_str(), merge_inputs.size(),
                  data.episode_returns.size(), data.size());
      return 0;
    }
    throw Error(ErrorCode::kInternal, "no subcommand was parsed");
  });
}
