#include "tools/demos/dataset_tools.h"

#include <algorithm>
#include <cstdio>
#include <numeric>

#include "core/common/error.h"
#include "core/demos/reader.h"
#include "tools/demos/demonstrator.h"

namespace apprentice::demo_tools {
namespace {

std::string Format(const char* fmt, double a) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, a);
  return buf;
}

template <typename T>
void Append(std::vector<T>& to, const std::vector<T>& from) {
  to.insert(to.end(), from.begin(), from.end());
}

}  // namespace

std::string FormatInfo(const std::string& path, const demos::DemoDataset& data) {
  std::vector<EpisodeSummary> episodes = Summarise(data);
  // Prefer the writer's exact (double) dense returns when they describe these episodes.
  if (data.episode_returns.size() == episodes.size()) {
    for (size_t i = 0; i < episodes.size(); ++i) episodes[i].dense_return = data.episode_returns[i];
  }
  std::string out;
  out += "file:     " + path + "\n";
  out += "task:     " + (data.task.empty() ? std::string("(not stated)") : data.task) + "\n";
  out += "source:   " + (data.source.empty() ? std::string("(not stated)") : data.source) + "\n";
  out += "obs_dim:  " + std::to_string(data.obs_dim) + "\n";
  out += "act_dim:  " + std::to_string(data.act_dim) + "\n";
  out += "steps:    " + std::to_string(data.size()) + "\n";
  out += "episodes: " + std::to_string(episodes.size()) + "\n";
  out += std::string("dense rewards: ") + (data.dense_rewards.empty() ? "absent (dense = rewards)" : "present") + "\n";
  out += "episode  steps  end         dense_return  sparse_return\n";
  for (size_t i = 0; i < episodes.size(); ++i) {
    const EpisodeSummary& e = episodes[i];
    char line[160];
    std::snprintf(line, sizeof line, "%7zu  %5d  %-10s  %12.2f  %13.2f\n", i, e.steps,
                  e.terminated ? "terminated" : "truncated", e.dense_return, e.sparse_return);
    out += line;
  }
  if (!episodes.empty()) {
    auto stats = [&](auto get) {
      double sum = 0, lo = get(episodes[0]), hi = lo;
      for (const EpisodeSummary& e : episodes) {
        sum += get(e);
        lo = std::min(lo, get(e));
        hi = std::max(hi, get(e));
      }
      return Format("%.2f", sum / episodes.size()) + " (min " + Format("%.2f", lo) + ", max " +
             Format("%.2f", hi) + ")";
    };
    out += "mean dense return:  " + stats([](const EpisodeSummary& e) { return e.dense_return; }) + "\n";
    out += "mean sparse return: " + stats([](const EpisodeSummary& e) { return e.sparse_return; }) + "\n";
  }
  return out;
}

demos::DemoDataset MergeFiles(const std::vector<std::string>& paths, const MergeOptions& options) {
  if (paths.empty()) throw Error(ErrorCode::kInvalidArgument, "merge: no input files");
  demos::DemoDataset out;
  std::vector<std::string> sources;
  bool all_dense = true;
  std::vector<demos::DemoDataset> parts;
  parts.reserve(paths.size());
  for (const std::string& path : paths) parts.push_back(demos::ReadDataset(path));
  for (const demos::DemoDataset& p : parts) all_dense = all_dense && !p.dense_rewards.empty();
  for (size_t k = 0; k < parts.size(); ++k) {
    demos::DemoDataset& part = parts[k];
    const std::string& path = paths[k];
    if (k == 0) {
      out.task = part.task;
      out.obs_dim = part.obs_dim;
      out.act_dim = part.act_dim;
    } else {
      if (part.obs_dim != out.obs_dim)
        throw Error(ErrorCode::kDataFile, path + ": obs_dim " + std::to_string(part.obs_dim) +
                                              " does not match obs_dim " + std::to_string(out.obs_dim) +
                                              " of " + paths[0]);
      if (part.act_dim != out.act_dim)
        throw Error(ErrorCode::kDataFile, path + ": act_dim " + std::to_string(part.act_dim) +
                                              " does not match act_dim " + std::to_string(out.act_dim) +
                                              " of " + paths[0]);
      if (!options.allow_mixed_tasks && part.task != out.task)
        throw Error(ErrorCode::kDataFile, path + ": task '" + part.task + "' differs from task '" + out.task +
                                              "' of " + paths[0] + " (--allow-mixed-tasks merges anyway)");
    }
    if (part.size() > 0 && !part.terminals.back() && !part.timeouts.back()) part.timeouts.back() = 1;
    sources.push_back(part.source);
    Append(out.observations, part.observations);
    Append(out.actions, part.actions);
    Append(out.rewards, part.rewards);
    if (all_dense) Append(out.dense_rewards, part.dense_rewards);
    Append(out.terminals, part.terminals);
    Append(out.timeouts, part.timeouts);
    Append(out.next_observations, part.next_observations);
    std::vector<double> returns = part.episode_returns;
    if (returns.size() != part.Episodes().size()) returns = part.ComputeEpisodeReturns();
    Append(out.episode_returns, returns);
  }
  out.source = "merge(";
  for (size_t k = 0; k < sources.size(); ++k) out.source += (k ? " + " : "") + sources[k];
  out.source += ")";
  return out;
}

}  // namespace apprentice::demo_tools
