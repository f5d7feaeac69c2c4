// DDPGfD over the real cluster on mountaincar-sparse1 (+1 only at the goal, 200 steps, 3 actions;
// the dense return is minus the episode length) from imperfect demonstrations made here: a
// scripted demonstrator that pumps energy only on the left part of the valley and coasts
// elsewhere. It always reaches the goal, but slowly (about 160 steps, where pumping everywhere
// takes about 128). The evaluation must reach the goal, keep it, and then get there faster
// than the demonstrations do: what reinforcement learning adds over imitating them. Two runs to
// compare: the same run without demonstrations (the control: it never reaches the goal) and one
// that stops when the demo-only pretraining ends (what the demonstrations alone give).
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

// Where the demonstrator stops pumping: it pushes in the direction of motion only while the car
// is left of this position, and coasts to the right of it.
constexpr float kPumpBelow = -0.4f;

// Scripted, imperfect MountainCar demonstrator (see the top of the file). Returns the file;
// *successes counts episodes that reached the goal, *mean_length their mean length.
std::string WriteMountainCarDemos(const std::filesystem::path& dir, int episodes, int* successes,
                                  double* mean_length) {
  auto env = envs::MakeEnv("mountaincar-sparse1");
  const envs::EnvSpec& spec = env->spec();
  demos::DemoDataset d;
  d.task = "mountaincar-sparse1";
  d.source = "scripted: a = sign(velocity) left of x = -0.4, else 0";
  d.obs_dim = spec.obs_dim;
  d.act_dim = spec.act_dim;
  std::vector<float> obs(spec.obs_dim), next(spec.obs_dim);
  *successes = 0;
  double length_sum = 0;
  for (int e = 0; e < episodes; ++e) {
    env->Reset(1000 + e, obs);
    for (int t = 0;; ++t) {
      const float a = obs[0] < kPumpBelow ? (obs[1] > 0 ? 1.0f : -1.0f) : 0.0f;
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
        length_sum += t + 1;
        break;
      }
    }
  }
  *mean_length = length_sum / episodes;
  const std::string path = (dir / "mountaincar-demos.h5").string();
  demos::WriteDataset(path, d);
  return path;
}

// The runs compared. kDdpgfd: DDPGfD from the demonstrations. kDemosOnly: the same, but no
// actor runs (only the evaluator), and the table needs more steps than the demonstrations hold
// before it serves batches, so the learner's last weights are those of its demo-only
// pretraining; it stays up, publishing them, until stopped: what the demonstrations alone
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
      min_size_to_sample: )" +
          std::string(mode == Mode::kDemosOnly ? "5000" : "500") + R"(
      samples_per_insert: 12.8   # batch 64 × one update per 5 env steps, whatever the load
      error_buffer: 2000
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
  return yaml;
}

double Success(const EvalTracker::Round& r) { return r.success; }

// Mean episode length of a round: the dense return is -1 a step (200 when the goal is missed).
double MeanLength(const EvalTracker::Round& r) { return -r.dense / r.episodes; }

// The DDPGfD run's final evaluation: kWindow rounds from version kFinal on, and the figure it
// must reach there. Measured on a 2-core machine (demonstrations: mean length 160.7; a
// demonstrator that pumps everywhere takes about 128): the goal from version 2–17; at v600,
// mean lengths 102, 114.5 and 118.5 with the machine otherwise idle, and 143–145.4 in 4 runs
// at load 30, where runs settled near 145 from v400 on. The demo-only policy never reached the
// goal (0 of 20 episodes, 4 runs).
constexpr uint64_t kFinal = 600;
constexpr size_t kWindow = 10;
constexpr double kFaster = 0.93;

// Mean success and length over the first kWindow rounds of 5 or more episodes from version
// kFinal on; false while fewer exist. *first is the first such version.
bool FinalRounds(const Observed& o, uint64_t* first, double* success, double* length) {
  std::vector<std::pair<uint64_t, const EvalTracker::Round*>> rounds;
  for (auto it = o.eval.rounds.lower_bound(kFinal);
       it != o.eval.rounds.end() && rounds.size() < kWindow; ++it)
    if (it->second.episodes >= 5) rounds.emplace_back(it->first, &it->second);
  if (rounds.size() < kWindow) return false;
  *first = rounds.front().first;
  *success = *length = 0;
  for (const auto& [v, r] : rounds) {
    *success += r->success / r->episodes / kWindow;
    *length += MeanLength(*r) / kWindow;
  }
  return true;
}

TEST(Cluster, SparseMountainCarLearnsWithDemonstrations) {
  Cluster setup("learner-mc-demos", "");
  int successes = 0;
  double demo_length = 0;
  const std::string demos = WriteMountainCarDemos(setup.dir(), 10, &successes, &demo_length);
  ASSERT_EQ(successes, 10) << "the scripted demonstrator should always reach the goal";
  std::cout << "demonstrations: 10 episodes, mean length " << demo_length << std::endl;
  setup.Keep();  // the demo file lives in its directory
  Cluster c("learner-mc", MountainCarConfig(Mode::kDdpgfd, demos));
  dds::Node node({0, c.run(), "test-observer"});
  testing::RunObserver observer(node);
  testing::StartCluster(c, 1);
  Observed o;
  // What the run must show, on the first kWindow rounds (5 episodes each) of versions from
  // kFinal on (60k updates: a fixed budget, so the final figure, not the best one): it keeps the
  // goal, and reaches it in at most kFaster of the demonstrations' own mean length.
  const double demo_target = kFaster * demo_length;
  uint64_t first = 0;
  double success = 0, length = 0;
  const double wall = testing::Watch(observer, o, 240s, [&](const Observed& o) {
    return FinalRounds(o, &first, &success, &length);
  });
  const bool measured = FinalRounds(o, &first, &success, &length);
  std::cout << kWindow << " rounds from v" << first << ": success " << success << ", mean length "
            << length << " (demonstrations " << demo_length << ", target " << demo_target << ")"
            << std::endl;
  const double best = o.eval.Best(5, Success);
  testing::Report("sparse_mountaincar_ddpgfd_success", o, wall, best);
  testing::PrintRounds(o);
  EXPECT_EQ(c.Stop("learner"), 0) << c.Logs();
  EXPECT_GE(best, 0.8) << c.Logs();
  ASSERT_TRUE(measured) << "fewer than " << kWindow << " rounds from v" << kFinal << "\n"
                        << c.Logs();
  EXPECT_GE(success, 0.9) << c.Logs();
  EXPECT_LE(length, demo_target) << c.Logs();
  std::filesystem::remove_all(setup.dir());
}

// What the demonstrations alone give: the policy the learner publishes when its demo-only
// pretraining ends, before any collected data is learned from (behaviour cloning with the
// Q-filter, and a critic, on demo batches), evaluated over 20 episodes.
TEST(Cluster, SparseMountainCarDemosOnly) {
  Cluster setup("learner-mc-demos", "");
  int successes = 0;
  double demo_length = 0;
  const std::string demos = WriteMountainCarDemos(setup.dir(), 10, &successes, &demo_length);
  setup.Keep();
  Cluster c("learner-mc-bc", MountainCarConfig(Mode::kDemosOnly, demos));
  dds::Node node({0, c.run(), "test-observer"});
  testing::RunObserver observer(node);
  testing::StartCluster(c, 0);
  Observed o;
  // The last pretraining version is 1500 / publish_every = 15 (and one more when it ends).
  const EvalTracker::Round* final_round = nullptr;
  auto evaluated = [&](const Observed& o) {
    for (const auto& [v, r] : o.eval.rounds)
      if (v >= 15 && r.episodes >= 20) final_round = &r;
    return final_round != nullptr;
  };
  const double wall = testing::Watch(observer, o, 60s, evaluated);
  evaluated(o);
  const double success = final_round ? final_round->success / final_round->episodes : -1;
  testing::Report("sparse_mountaincar_demos_only_success", o, wall, success);
  testing::PrintRounds(o);
  EXPECT_EQ(c.Stop("learner"), 0) << c.Logs();
  ASSERT_NE(final_round, nullptr) << "the pretrained policy was not evaluated\n" << c.Logs();
  std::cout << "demo-only policy: success " << success << ", mean length "
            << MeanLength(*final_round) << " (demonstrations " << demo_length << ")" << std::endl;
  // Imitation alone does not reach what the DDPGfD run must: the threshold there measures what
  // learning from collected data adds.
  EXPECT_FALSE(success >= 0.9 && MeanLength(*final_round) <= kFaster * demo_length) << c.Logs();
  std::filesystem::remove_all(setup.dir());
}

// The control: the same run without demonstrations. Exploration noise alone practically never
// reaches the goal in 200 steps, so what the run above reaches comes from the demonstrations.
TEST(Cluster, SparseMountainCarWithoutDemonstrationsStaysNearZero) {
  Cluster c("learner-mc-nodemos", MountainCarConfig(Mode::kNoDemos, ""));
  dds::Node node({0, c.run(), "test-observer"});
  testing::RunObserver observer(node);
  testing::StartCluster(c, 1);
  Observed o;
  const double wall = testing::Watch(observer, o, 15s, [](const Observed&) { return false; });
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
