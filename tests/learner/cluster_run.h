// Shared by the cluster tests: start a whole run (replay server, learner, actors, evaluator) and
// watch its evaluation episodes and learner stats until a goal or a deadline.
#pragma once

#include <chrono>
#include <cmath>
#include <thread>

#include "core/dds/node.h"
#include "core/dds/reader.h"
#include "core/demos/writer.h"
#include "core/envs/registry.h"
#include "tests/learner/cluster.h"

namespace apprentice::learner::testing {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

struct Observed {
  EvalTracker eval;
  uint64_t env_steps = 0, updates = 0, policy_version = 0;
  double updates_per_s_sum = 0;
  int stats = 0;
  double wait_fraction_sum = 0;
};

// The test's readers of evaluation episodes and learner stats. Make it before StartCluster:
// both topics are volatile, so a reader made after the evaluator's first round (which can come
// a second after the start) would never see it.
struct RunObserver {
  explicit RunObserver(dds::Node& node)
      : episodes(node, dds::TopicTraits<dds::EpisodeResult>::kName, dds::TopicKind::kControl, {},
                 256),
        stats(node),
        episode_check(node.run_id(), {}, nullptr),
        stats_check(node.run_id(), {}, nullptr) {}
  dds::Reader<dds::EpisodeResult> episodes;
  dds::Reader<dds::LearnerStats> stats;
  dds::Validator<dds::EpisodeResult> episode_check;
  dds::Validator<dds::LearnerStats> stats_check;
};

// Watches the run until done(observed) or the deadline; returns the wall seconds taken.
template <typename Done>
inline double Watch(RunObserver& r, Observed& o, std::chrono::seconds limit, Done done) {
  const auto start = Clock::now();
  auto last_print = start;
  while (Clock::now() - start < limit) {
    r.episodes.Wait(200ms);
    r.episodes.TakeValid(r.episode_check, [&](const dds::EpisodeResult& e) { o.eval.Add(e); });
    r.stats.TakeValid(r.stats_check, [&](const dds::LearnerStats& s) {
      o.env_steps = s.env_steps;
      o.updates = s.updates;
      o.policy_version = s.policy_version;
      if (s.updates_per_s > 0) {
        o.updates_per_s_sum += s.updates_per_s;
        o.wait_fraction_sum += s.sample_wait_fraction;
        ++o.stats;
      }
    });
    if (Clock::now() - last_print > 10s) {
      last_print = Clock::now();
      std::cout << "t=" << std::chrono::duration<double>(last_print - start).count()
                << "s env_steps=" << o.env_steps << " updates=" << o.updates << " v"
                << o.policy_version << " rounds=" << o.eval.rounds.size() << std::endl;
    }
    if (done(o)) break;
  }
  return std::chrono::duration<double>(Clock::now() - start).count();
}

inline void Report(const char* name, const Observed& o, double wall, double best) {
  std::cout << "RESULT " << name << ": best_eval=" << best << " env_steps=" << o.env_steps
            << " updates=" << o.updates << " wall_s=" << wall
            << " updates_per_s=" << (o.stats ? o.updates_per_s_sum / o.stats : 0)
            << " sample_wait=" << (o.stats ? o.wait_fraction_sum / o.stats : 0)
            << " versions=" << o.policy_version << std::endl;
}

// One line per evaluated policy version: its episodes and mean figures.
inline void PrintRounds(const Observed& o) {
  for (const auto& [v, r] : o.eval.rounds) {
    if (r.episodes == 0) continue;
    std::cout << "eval v" << v << ": episodes=" << r.episodes << " dense=" << r.dense / r.episodes
              << " sparse=" << r.sparse / r.episodes << " success=" << r.success / r.episodes
              << "\n";
  }
  std::cout << std::flush;
}

inline void StartCluster(Cluster& c, int actors) {
  c.Start("replay", APPRENTICE_REPLAY_BIN, {});
  c.Start("learner", APPRENTICE_LEARNER_BIN, {});
  for (int i = 0; i < actors; ++i)
    c.Start("actor-" + std::to_string(i), APPRENTICE_ACTOR_BIN,
            {"--index", std::to_string(i), "--num-actors", std::to_string(actors)}, 15);
  c.Start("evaluator", APPRENTICE_ACTOR_BIN, {"--eval"}, 10);
}

}  // namespace apprentice::learner::testing
