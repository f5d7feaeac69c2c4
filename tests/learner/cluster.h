// A whole run as child processes for the learner's integration tests: apprentice-replay-server,
// apprentice-actor(s), the evaluator and apprentice-learner, each with its log in the test's
// directory, over loopback DDS with a unique run id. The test observes the run through its own
// DDS node (evaluation episodes, learner stats, policy weights).
#pragma once

#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "core/dds/node.h"
#include "core/dds/reader.h"
#include "core/dds/validation.h"
#include "tests/common/subprocess.h"

namespace apprentice::learner::testing {

inline std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class Cluster {
 public:
  // yaml: the run's config without run.name/run.dir (added here).
  Cluster(const std::string& prefix, const std::string& yaml)
      : run_(apprentice::testing::UniqueRunId(prefix)),
        dir_(std::filesystem::temp_directory_path() / run_) {
    std::filesystem::create_directories(dir_);
    config_ = (dir_ / "config.yaml").string();
    std::ofstream(config_) << "run: {name: " << run_ << ", dir: " << dir_.string() << ", seed: 1}\n" << yaml;
  }
  ~Cluster() {
    StopAll();
    if (!keep_) std::filesystem::remove_all(dir_);
  }

  const std::string& run() const { return run_; }
  const std::filesystem::path& dir() const { return dir_; }
  const std::string& config() const { return config_; }
  void Keep() { keep_ = true; }

  // Starts program with the run's config and extra arguments; output goes to <dir>/<name>.log.
  // nice_level > 0 lowers the process's CPU priority (actors would otherwise take the cores the
  // learner needs on a small machine).
  void Start(const std::string& name, const std::string& program, const std::vector<std::string>& args,
             int nice_level = 0) {
    std::string cmd = "exec " + (nice_level > 0 ? "nice -n " + std::to_string(nice_level) + " " : std::string()) + "'" + program + "' --config '" + config_ + "' --id " + name;
    for (const auto& a : args) cmd += " '" + a + "'";
    cmd += " >'" + Log(name) + "' 2>&1";
    order_.push_back(name);
    children_[name] = std::make_unique<apprentice::testing::ChildProcess>("/bin/sh", std::vector<std::string>{"-c", cmd});
  }
  std::string Log(const std::string& name) const { return (dir_ / (name + ".log")).string(); }
  apprentice::testing::ChildProcess& child(const std::string& name) { return *children_.at(name); }

  // SIGTERM, then the exit code within timeout (nullopt: had to be killed).
  std::optional<int> Stop(const std::string& name, std::chrono::milliseconds timeout = std::chrono::seconds(15)) {
    auto it = children_.find(name);
    if (it == children_.end()) return std::nullopt;
    it->second->Signal(SIGTERM);
    return it->second->Wait(timeout);
  }
  void StopAll() {
    for (auto it = order_.rbegin(); it != order_.rend(); ++it) Stop(*it, std::chrono::seconds(10));
  }
  // The tail of every log, for a failing test's output.
  std::string Logs(size_t tail = 2500) const {
    std::string out;
    for (const auto& name : order_) {
      const std::string text = ReadText(Log(name));
      out += "----- " + name + " -----\n" + (text.size() > tail ? text.substr(text.size() - tail) : text);
    }
    return out;
  }

 private:
  std::string run_;
  std::filesystem::path dir_;
  std::string config_;
  std::vector<std::string> order_;
  std::map<std::string, std::unique_ptr<apprentice::testing::ChildProcess>> children_;
  bool keep_ = false;
};

// Evaluation rounds as the test sees them: episodes grouped by policy version.
struct EvalTracker {
  struct Round {
    int episodes = 0;
    double dense = 0, sparse = 0, success = 0;
  };
  std::map<uint64_t, Round> rounds;
  void Add(const dds::EpisodeResult& e) {
    if (!e.evaluation) return;
    Round& r = rounds[e.policy_version];
    ++r.episodes;
    r.dense += e.dense_return;
    r.sparse += e.sparse_return;
    r.success += e.success ? 1 : 0;
  }
  // Best mean over rounds with at least min_episodes episodes; what(Round) picks the figure.
  template <typename F>
  double Best(int min_episodes, F what, uint64_t* version = nullptr) const {
    double best = -1e300;
    for (const auto& [v, r] : rounds) {
      if (r.episodes < min_episodes) continue;
      const double m = what(r) / r.episodes;
      if (m > best) {
        best = m;
        if (version != nullptr) *version = v;
      }
    }
    return best;
  }
};

}  // namespace apprentice::learner::testing
