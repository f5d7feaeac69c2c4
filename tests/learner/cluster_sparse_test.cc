// DDPGfD over the real cluster on mountaincar-sparse1 (+1 only at the goal, 200 steps) with a
// small scripted demonstration file made here: the evaluation must reach the goal and keep it
// while the learner goes on learning from collected data. Two runs to compare: the same run
// without demonstrations (the control: it never reaches the goal) and one that stops when the
// demo-only pretraining ends (what the demonstrations alone give).
#include <gtest/gtest.h>

#include "core/demos/writer.h"
#include "core/envs/registry.h"
#include "tests/learner/cluster_run.h"

namespace apprentice::learner {
namespace {

using namespace std::chrono_literals;
using testing::Cluster;
using testing::EvalTracker;
using testing::Observed;

// Scripted MountainCar demonstrator: push in the direction of motion (pumps energy).
std::string WriteMountainCarDemos(const std::filesystem::path& dir, int episodes, int* successes) {
  auto env = envs::MakeEnv("mountaincar-sparse1");
  const envs::EnvSpec& spec = env->spec();
  demos::DemoDataset d;
  d.task = "mountaincar-sparse1";
  d.source = "scripted: a = sign(velocity)";
  d.obs_dim = spec.obs_dim;
  d.act_dim = spec.act_dim;
  std::vector<float> obs(spec.obs_dim), next(spec.obs_dim);
  *successes = 0;
  for (int e = 0; e < episodes; ++e) {
    env->Reset(1000 + e, obs);
    for (int t = 0;; ++t) {
      const float a = obs[1] > 0 ? 1.0f : -1.0f;
      const envs::StepResult r = env->Step(std::span<const float>(&a, 1), next);
      d.observations.insert(d.observations.end(), obs.begin(), obs.end());
      d.actions.push_back(a);
      d.rewards.push_back(static_cast<float>(r.reward));
      d.dense_rewards.push_back(static_cast<float>(r.dense_reward));
      d.terminals.push_back(r.terminated ? 1 : 0);
      d.timeouts.push_back(!r.terminated && r.truncated ? 1 : 0);
      d.next_observations.insert(d.next_observations.end(), next.begin(), next.end());
      obs = next;
      if (r.terminated || r.truncated) {
        *successes += r.success || r.reward > 0 ? 1 : 0;
        break;
      }
    }
  }
  const std::string path = (dir / "mountaincar-demos.h5").string();
  demos::WriteDataset(path, d);
  return path;
}

// The runs compared. kDdpgfd: DDPGfD from the demonstrations. kDemosOnly: the same, but the
// learner stops after its demo-only pretraining (max_updates 1): what the demonstrations alone
// give (behaviour cloning with the Q-filter, and a critic, on demo batches; no collected data),
// evaluated over 20 episodes. kNoDemos: the same network, noise, replay and learner without
// demonstrations (DDPG with n-step returns and PER, no pretraining, no BC loss).
enum class Mode { kDdpgfd, kDemosOnly, kNoDemos };

std::string MountainCarConfig(Mode mode, const std::string& demos) {
  const bool fd = mode != Mode::kNoDemos;
  std::string yaml = "dds: {domain: 0}\ntask: {name: mountaincar-sparse1}\n";
  yaml += fd ? "algorithm: ddpgfd\ndemos: {path: " + demos + "}\n" : "algorithm: ddpg\n";
  yaml += R"(
policy: {hidden: [64, 64], normalise_observations: true}
actor: {envs: 4, chunk_length: 20, noise: {type: gaussian, scale: 0.2}}
)";
  yaml += mode == Mode::kDemosOnly ? "evaluator: {episodes: 20}\n" : "evaluator: {episodes: 5}\n";
  yaml += R"(replay:
  obs_dim: 2
  act_dim: 1
)";
  if (fd) yaml += "  demos: " + demos + "\n";
  yaml += R"(  max_request_wait_ms: 500
  tables:
    prioritized:
      capacity: 100000
      alpha: 0.6
      beta0: 0.4
      demo_bonus: 1.0
      min_size_to_sample: 500
      samples_per_insert: 0
      max_chunk_steps: 20
      max_batch_size: 256
      max_sequence_length: 11
learner:
  table: prioritized
  send_priorities: true
  batch_size: 64
  n_step: 10
  gamma: 0.99
  lambda_n: 1.0
  critic_l2: 1e-5
  critic: {hidden: [64, 64]}
  actor_lr: 1e-3
  critic_lr: 1e-3
  publish_every: 100
  checkpoint: {every_s: 0}
)";
  yaml += fd ? "  min_demo_fraction: 0.25\n  pretrain: {steps: 1500, actor: true}\n"
               "  bc: {weight: 1.0, q_filter: true}\n"
             : "  min_demo_fraction: 0\n  pretrain: {steps: 0}\n  bc: {weight: 0}\n";
  if (mode == Mode::kDemosOnly) yaml += "  max_updates: 1\n";
  return yaml;
}

double Success(const EvalTracker::Round& r) { return r.success; }

TEST(Cluster, SparseMountainCarLearnsWithDemonstrations) {
  Cluster setup("learner-mc-demos", "");
  int successes = 0;
  const std::string demos = WriteMountainCarDemos(setup.dir(), 10, &successes);
  ASSERT_EQ(successes, 10) << "the scripted demonstrator should always reach the goal";
  setup.Keep();  // the demo file lives in its directory
  Cluster c("learner-mc", MountainCarConfig(Mode::kDdpgfd, demos));
  dds::Node node({0, c.run(), "test-observer"});
  testing::StartCluster(c, 1);
  Observed o;
  // After the goal, training goes on for kLater versions (100 updates each) on collected data.
  constexpr uint64_t kLater = 100;
  auto later = [&](const Observed& o, int* rounds) {
    uint64_t goal_version = 0;
    if (o.eval.Best(5, Success, &goal_version) < 0.8) return -1.0;
    double sum = 0;
    *rounds = 0;
    for (const auto& [v, r] : o.eval.rounds) {
      if (v <= goal_version + kLater || r.episodes < 5) continue;
      sum += r.success / r.episodes;
      ++*rounds;
    }
    return *rounds ? sum / *rounds : -1.0;
  };
  int later_rounds = 0;
  const double wall = testing::Watch(node, o, 200s, [&](const Observed& o) {
    int n = 0;
    return later(o, &n) >= 0 && n >= 10;
  });
  const double later_success = later(o, &later_rounds);
  std::cout << "mean success over " << later_rounds << " rounds after v(goal)+" << kLater << ": "
            << later_success << std::endl;
  const double best = o.eval.Best(5, Success);
  const double best_sparse = o.eval.Best(5, [](const EvalTracker::Round& r) { return r.sparse; });
  testing::Report("sparse_mountaincar_ddpgfd_success", o, wall, best);
  testing::PrintRounds(o);
  std::cout << "best mean sparse return " << best_sparse << std::endl;
  EXPECT_EQ(c.Stop("learner"), 0) << c.Logs();
  // Measured (5 runs on a loaded 2-core machine): the goal within 0.7–0.8 s; in 3 of 3 runs
  // the 10 later rounds by 5.2–5.7 s, every one at 1.0. The demo-only policies are less steady:
  // the end of pretraining gave 0.75, 1.0 and 0.75 over 20 episodes (SparseMountainCarDemosOnly)
  // and single rounds of 0.4–0.8 here. Success alone cannot tell this run from behaviour
  // cloning on these demonstrations; what the RL phase must add is that it keeps the goal while
  // it learns from collected data.
  EXPECT_GE(best, 0.8) << c.Logs();
  ASSERT_GE(later_rounds, 10) << c.Logs();
  EXPECT_GE(later_success, 0.9) << c.Logs();
  std::filesystem::remove_all(setup.dir());
}

// What the demonstrations alone give: the policy the learner publishes when its demo-only
// pretraining ends, before any collected data is learned from.
TEST(Cluster, SparseMountainCarDemosOnly) {
  Cluster setup("learner-mc-demos", "");
  int successes = 0;
  const std::string demos = WriteMountainCarDemos(setup.dir(), 10, &successes);
  setup.Keep();
  Cluster c("learner-mc-bc", MountainCarConfig(Mode::kDemosOnly, demos));
  dds::Node node({0, c.run(), "test-observer"});
  testing::StartCluster(c, 1);
  Observed o;
  // The last pretraining version is 1500 / publish_every = 15 (and one more when it ends).
  auto final_round = [](const Observed& o) {
    double s = -1;
    for (const auto& [v, r] : o.eval.rounds)
      if (v >= 15 && r.episodes >= 20) s = r.success / r.episodes;
    return s;
  };
  const double wall =
      testing::Watch(node, o, 60s, [&](const Observed& o) { return final_round(o) >= 0; });
  const double best = final_round(o);
  testing::Report("sparse_mountaincar_demos_only_success", o, wall, best);
  testing::PrintRounds(o);
  EXPECT_EQ(c.Stop("learner"), 0) << c.Logs();
  // The end of pretraining was evaluated. Measured 0.75, 1.0 and 0.75 (3 runs; after only 400
  // of the 1500 updates, 1.0 once): the demonstrations alone nearly solve this task, so no
  // success threshold separates DDPGfD from them here.
  EXPECT_GE(best, 0.0) << "the pretrained policy was not evaluated\n" << c.Logs();
  std::filesystem::remove_all(setup.dir());
}

// The control: the same run without demonstrations. Exploration noise alone practically never
// reaches the goal in 200 steps, so what the run above reaches comes from the demonstrations.
TEST(Cluster, SparseMountainCarWithoutDemonstrationsStaysNearZero) {
  Cluster c("learner-mc-nodemos", MountainCarConfig(Mode::kNoDemos, ""));
  dds::Node node({0, c.run(), "test-observer"});
  testing::StartCluster(c, 1);
  Observed o;
  const double wall = testing::Watch(node, o, 15s, [](const Observed&) { return false; });
  const double best = o.eval.Best(5, Success);
  testing::Report("sparse_mountaincar_ddpg_nodemos_success", o, wall, best);
  testing::PrintRounds(o);
  EXPECT_EQ(c.Stop("learner"), 0) << c.Logs();
  ASSERT_GT(o.eval.rounds.size(), 10u) << "the evaluator evaluated no learned policies\n"
                                       << c.Logs();
  // Measured 0 in every round: 776 and 1028 rounds in 40 s (9.0M and 11.9M env steps), 173
  // and 280 in 15 s (3.1M and 4.6M). One success in a round of 5 is allowed.
  EXPECT_LE(best, 0.2) << c.Logs();
}

}  // namespace
}  // namespace apprentice::learner
