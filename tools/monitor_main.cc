// apprentice-monitor: watch a run's stats topics live, log them as CSV/JSONL, plot curves.
//   apprentice-monitor --run NAME [--csv F] [--jsonl F] [--record F] [--duration S] [--rows N]
//                      [--plain]
//   apprentice-monitor plot --csv F [--csv G ...] [--label A ...] [--field NAME ...] --out P.png
// Exit codes: 0 ok, 1 runtime failure, 2 usage or bad input file.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <thread>

#include "core/common/error.h"
#include "core/common/signals.h"
#include "core/dds/node.h"
#include "core/plot/line_plot.h"
#include "core/runtime/process_main.h"
#include "tools/curve_files.h"
#include "tools/curve_plot.h"
#include "tools/stats_collector.h"

using namespace apprentice;

namespace {

void PrintLive(const tools::MonitorRow& r, const std::string& run, bool refresh) {
  if (refresh) std::printf("\033[H\033[2J");
  std::printf("apprentice run '%s'   %.0f s\n", run.c_str(), r.wall_s);
  std::printf("  actors %-3d env steps %-10llu %9.0f steps/s\n", r.actors,
              static_cast<unsigned long long>(r.env_steps), r.env_steps_per_s);
  std::printf("  learner updates %-10llu %9.1f updates/s   policy v%llu\n",
              static_cast<unsigned long long>(r.learner_updates), r.updates_per_s,
              static_cast<unsigned long long>(r.policy_version));
  std::printf("  losses critic %.4g actor %.4g   mean Q %.4g\n", r.critic_loss, r.actor_loss,
              r.mean_q);
  std::printf("  replay size %llu (demos %llu)   %.0f samples/s\n",
              static_cast<unsigned long long>(r.replay_size),
              static_cast<unsigned long long>(r.demo_count), r.replay_samples_per_s);
  std::printf("  return train %.2f (sparse %.2f)   eval %.2f over %llu episodes (success %.0f%%)\n",
              r.train_return, r.train_sparse_return, r.eval_return,
              static_cast<unsigned long long>(r.eval_episodes), 100 * r.eval_success);
  std::printf("  discriminator v%llu accuracy expert %.2f policy %.2f\n",
              static_cast<unsigned long long>(r.discriminator_version), r.disc_expert_accuracy,
              r.disc_policy_accuracy);
  std::printf(
      "  rejected samples: learner %llu actors %llu evaluator %llu replay %llu monitor %llu\n",
      static_cast<unsigned long long>(r.learner_rejects),
      static_cast<unsigned long long>(r.actor_rejects),
      static_cast<unsigned long long>(r.evaluator_rejects),
      static_cast<unsigned long long>(r.replay_rejects),
      static_cast<unsigned long long>(r.rejected));
  std::fflush(stdout);
}

void PrintPlainHeader() {
  std::printf("%8s %10s %9s %10s %9s %9s %10s %10s %10s %8s\n", "wall_s", "env_steps", "steps/s",
              "updates", "upd/s", "replay", "critic", "train_ret", "eval_ret", "d_acc");
}

void PrintPlain(const tools::MonitorRow& r) {
  std::printf("%8.1f %10llu %9.0f %10llu %9.1f %9llu %10.4g %10.2f %10.2f %8.2f\n", r.wall_s,
              static_cast<unsigned long long>(r.env_steps), r.env_steps_per_s,
              static_cast<unsigned long long>(r.learner_updates), r.updates_per_s,
              static_cast<unsigned long long>(r.replay_size), r.critic_loss, r.train_return,
              r.eval_return, 0.5 * (r.disc_expert_accuracy + r.disc_policy_accuracy));
  std::fflush(stdout);
}

int Plot(const tools::CurveRequest& request, const std::vector<std::string>& references,
         const std::string& out) {
  tools::CurveRequest r = request;
  for (const auto& ref : references) {
    // [FIELD:]NAME=VALUE
    const auto colon = ref.find(':');
    const std::string field = colon == std::string::npos ? "" : ref.substr(0, colon);
    const std::string level = colon == std::string::npos ? ref : ref.substr(colon + 1);
    const auto eq = level.rfind('=');
    double y = 0;
    try {
      if (eq == std::string::npos || eq == 0) throw std::invalid_argument(ref);
      size_t used = 0;
      y = std::stod(level.substr(eq + 1), &used);
      if (used != level.size() - eq - 1) throw std::invalid_argument(ref);
    } catch (const std::exception&) {
      throw Error(ErrorCode::kInvalidArgument,
                  "--reference '" + ref +
                      "': expected [FIELD:]NAME=VALUE, e.g. eval_return:demonstrations=794");
    }
    r.references.push_back({field, {level.substr(0, eq), y}});
  }
  plot::WritePng(out, tools::BuildCurvePanels(r), 640, 440, static_cast<int>(r.x_axes.size()));
  std::printf("wrote %s\n", out.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"apprentice-monitor: live view of a run's stats topics, CSV/JSONL logs, PNG plots"};
  std::string run = "apprentice", csv, jsonl, record;
  uint32_t domain = 0;
  double duration = 0, period_s = 1.0;
  int rows = 0;
  bool plain = false;
  app.add_option("--run", run, "run name (DDS partition)");
  app.add_option("--domain", domain, "DDS domain id");
  app.add_option("--csv", csv, "append one CSV row per reading to this file");
  app.add_option("--jsonl", jsonl, "append one JSON object per reading to this file");
  app.add_option("--record", record,
                 "append every field of every stats sample (extras included) to this file, in "
                 "long format: wall_s,env_steps,topic,sender,incarnation,seq,field,value");
  app.add_option("--duration", duration, "stop after this many seconds (0: until Ctrl-C)");
  app.add_option("--rows", rows, "stop after this many readings (0: no limit)");
  app.add_option("--period", period_s, "seconds between readings")->check(CLI::PositiveNumber);
  app.add_flag("--plain", plain, "one line per reading instead of a screen refreshed in place");
  runtime::CommonOptions security;  // --secure and --identity (default identity: operator)
  runtime::AddSecurityOptions(app, security);

  auto* plot_cmd = app.add_subcommand(
      "plot",
      "learning curves from monitor CSVs or recorder files as a PNG; runs with the same "
      "--label are drawn as their mean and 10th-90th percentile band");
  tools::CurveRequest curves;
  std::vector<std::string> fields, references;
  std::string plot_out = "curves.png";
  plot_cmd->add_option("--csv", curves.files, "monitor CSV or --record file (repeat for runs)")
      ->required();
  plot_cmd->add_option("--label", curves.labels, "legend label per file (default: file name)");
  plot_cmd->add_option("--field,--y", fields,
                       "monitor column or recorded field (topic.name or name; repeat) "
                       "[default: eval_return eval_success]");
  plot_cmd->add_option("--x", curves.x_axes, "x axes, one panel column each")
      ->check(CLI::IsMember({"env_steps", "wall_s"}));
  plot_cmd->add_option("--reference", references,
                       "a level drawn as a dashed line, [FIELD:]NAME=VALUE (in FIELD's panels, "
                       "or all), e.g. eval_return:demonstrations=794");
  plot_cmd->add_option("--out", plot_out, "PNG file to write");
  plot_cmd->add_option("--title", curves.title, "title prefix of every panel");
  if (auto code = runtime::ParseCommandLine(app, argc, argv)) return *code;

  return runtime::RunGuarded("monitor", security, [&] {
    if (*plot_cmd) {
      if (!fields.empty()) curves.fields = fields;
      curves.skip_missing_fields = fields.empty();  // the defaults: whichever the files have
      return Plot(curves, references, plot_out);
    }

    dds::Node node({domain, run, "monitor-" + std::to_string(getpid())});
    tools::StatsCollector collector(node);
    tools::RowLog log(csv, jsonl);
    std::unique_ptr<tools::StatsRecorder> recorder;
    if (!record.empty()) recorder = std::make_unique<tools::StatsRecorder>(record);
    const bool refresh = !plain && isatty(STDOUT_FILENO);
    if (!refresh) PrintPlainHeader();
    const auto start = std::chrono::steady_clock::now();
    collector.RecordTo(recorder.get(), start);
    auto next = start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                            std::chrono::duration<double>(period_s));
    int printed = 0;
    auto next_gap_warning = start;
    // Started by the launcher: it also stops when the launcher is gone (kill -9), should the
    // parent-death signal not arrive.
    const char* parent_env = std::getenv("APPRENTICE_DIE_WITH_PARENT");
    const long parent = parent_env != nullptr ? std::atol(parent_env) : 0;
    while (!TerminationRequested() && !(parent > 0 && getppid() != static_cast<pid_t>(parent))) {
      collector.Poll();
      const auto now = std::chrono::steady_clock::now();
      const double wall = std::chrono::duration<double>(now - start).count();
      if (now >= next) {
        next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(
            std::chrono::duration<double>(period_s));
        const auto row = collector.Row(wall);
        log.Append(row);
        if (recorder) recorder->Flush();
        if (tools::UnaccountedBeyondTransit(row) && now >= next_gap_warning) {
          next_gap_warning = now + std::chrono::seconds(30);
          std::fprintf(
              stderr,
              "apprentice-monitor: warning: %lld acknowledged actor steps are neither inserted, "
              "rejected nor counted as lost by the replay server (acknowledged %llu, inserted "
              "%llu)\n",
              static_cast<long long>(tools::UnaccountedSteps(row)),
              static_cast<unsigned long long>(row.actor_steps_acked),
              static_cast<unsigned long long>(row.replay_inserts));
        }
        refresh ? PrintLive(row, run, true) : PrintPlain(row);
        if (rows > 0 && ++printed >= rows) break;
      }
      if (duration > 0 && wall >= duration) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    collector.Poll();  // what arrived since the last reading reaches the record too
    if (recorder) recorder->Flush();
    // Everything is written. Leaving the DDS domain can block for long on peers that vanished
    // (a killed launcher's processes, with DDS Security on); the monitor holds nothing more, so
    // it does not wait for that more than a few seconds.
    std::thread([] {
      std::this_thread::sleep_for(std::chrono::seconds(5));
      std::_Exit(0);
    }).detach();
    return 0;
  });
}
