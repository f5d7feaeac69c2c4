// The first complete loop over the REAL multi-process cluster: apprentice-replay-server,
// apprentice-actor, the evaluator (apprentice-actor --eval) and apprentice-learner as child
// processes on loopback DDS with a unique run id.
//   DenseInvertedPendulumLearns: TD3 on dense InvertedPendulum; the evaluation return must rise
//     far above the random policy's (about 5–10).
//   SparseMountainCarLearnsWithDemonstrations: DDPGfD on mountaincar-sparse1 (+1 only at the goal)
//     with a small scripted demonstration file made here; evaluation must reach the goal.
// Both print the figures (returns, env steps, wall time, updates/s) the report quotes.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "core/demos/writer.h"
#include "core/envs/registry.h"
#include "core/dds/node.h"
#include "core/dds/reader.h"
#include "tests/learner/cluster.h"

namespace apprentice::learner {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
using testing::Cluster;
using testing::EvalTracker;

struct Observed {
  EvalTracker eval;
  uint64_t env_steps = 0, updates = 0, policy_version = 0;
  double updates_per_s_sum = 0;
  int stats = 0;
  double wait_fraction_sum = 0;
};

// Watches the run until done(observed) or the deadline; returns the wall seconds taken.
template <typename Done>
double Watch(dds::Node& node, Observed& o, std::chrono::seconds limit, Done done) {
  dds::Reader<dds::EpisodeResult> episodes(node, dds::TopicTraits<dds::EpisodeResult>::kName,
                                           dds::TopicKind::kControl, {}, 256);
  dds::Reader<dds::LearnerStats> stats(node);
  dds::Validator<dds::EpisodeResult> ve(node.run_id(), {}, nullptr);
  dds::Validator<dds::LearnerStats> vs(node.run_id(), {}, nullptr);
  const auto start = Clock::now();
  auto last_print = start;
  while (Clock::now() - start < limit) {
    episodes.Wait(200ms);
    episodes.TakeValid(ve, [&](const dds::EpisodeResult& e) { o.eval.Add(e); });
    stats.TakeValid(vs, [&](const dds::LearnerStats& s) {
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
      std::cout << "t=" << std::chrono::duration<double>(last_print - start).count() << "s env_steps=" << o.env_steps
                << " updates=" << o.updates << " v" << o.policy_version << " rounds=" << o.eval.rounds.size()
                << std::endl;
    }
    if (done(o)) break;
  }
  return std::chrono::duration<double>(Clock::now() - start).count();
}

void Report(const char* name, const Observed& o, double wall, double best) {
  std::cout << "RESULT " << name << ": best_eval=" << best << " env_steps=" << o.env_steps << " updates=" << o.updates
            << " wall_s=" << wall << " updates_per_s=" << (o.stats ? o.updates_per_s_sum / o.stats : 0)
            << " sample_wait=" << (o.stats ? o.wait_fraction_sum / o.stats : 0) << " versions=" << o.policy_version
            << std::endl;
}

void StartCluster(Cluster& c, int actors) {
  c.Start("replay", APPRENTICE_REPLAY_BIN, {});
  c.Start("learner", APPRENTICE_LEARNER_BIN, {});
  for (int i = 0; i < actors; ++i)
    c.Start("actor-" + std::to_string(i), APPRENTICE_ACTOR_BIN,
            {"--index", std::to_string(i), "--num-actors", std::to_string(actors)});
  c.Start("evaluator", APPRENTICE_ACTOR_BIN, {"--eval"});
}

TEST(Cluster, DenseInvertedPendulumLearns) {
  Cluster c("learner-ip", R"(dds: {domain: 0}
task: {name: inverted-pendulum}
algorithm: td3
policy: {hidden: [64, 64]}
actor: {envs: 4, chunk_length: 16, noise: {type: gaussian, scale: 0.1}}
evaluator: {episodes: 3}
replay:
  obs_dim: 4
  act_dim: 1
  max_request_wait_ms: 500
  tables:
    prioritized: {enabled: false}
    uniform:
      enabled: true
      capacity: 200000
      min_size_to_sample: 1000
      samples_per_insert: 128       # batch 128 × 1 update per env step
      error_buffer: 4000
      max_chunk_steps: 16
      max_batch_size: 256
learner:
  batch_size: 128
  critic: {hidden: [64, 64]}
  actor_lr: 1e-3
  critic_lr: 1e-3
  publish_every: 100
  checkpoint: {every_s: 0}
)");
  dds::Node node({0, c.run(), "test-observer"});
  StartCluster(c, 1);
  Observed o;
  const double wall = Watch(node, o, 150s, [](const Observed& o) {
    return o.eval.Best(3, [](const EvalTracker::Round& r) { return r.dense; }) >= 500;
  });
  const double best = o.eval.Best(3, [](const EvalTracker::Round& r) { return r.dense; });
  Report("dense_inverted_pendulum_td3", o, wall, best);
  EXPECT_EQ(c.Stop("learner"), 0) << c.Logs();
  EXPECT_TRUE(std::filesystem::exists(c.dir() / "checkpoints" / "learner.ckpt"));
  // Random actions keep the pole up for about 5–10 steps; a learning loop gets far beyond.
  EXPECT_GE(best, 200.0) << c.Logs();
  EXPECT_GT(o.policy_version, 1u);
}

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

TEST(Cluster, SparseMountainCarLearnsWithDemonstrations) {
  Cluster setup("learner-mc-demos", "");
  int successes = 0;
  const std::string demos = WriteMountainCarDemos(setup.dir(), 10, &successes);
  ASSERT_EQ(successes, 10) << "the scripted demonstrator should always reach the goal";
  setup.Keep();  // the demo file lives in its directory
  Cluster c("learner-mc", "dds: {domain: 0}\n"
                          "task: {name: mountaincar-sparse1}\n"
                          "algorithm: ddpgfd\n"
                          "demos: {path: " + demos + "}\n" + R"(
policy: {hidden: [64, 64], normalise_observations: true}
actor: {envs: 4, chunk_length: 20, noise: {type: gaussian, scale: 0.2}}
evaluator: {episodes: 5}
replay:
  obs_dim: 2
  act_dim: 1
  demos: )" + demos + R"(
  max_request_wait_ms: 500
  tables:
    prioritized:
      capacity: 100000
      alpha: 0.6
      beta0: 0.4
      demo_bonus: 1.0
      min_size_to_sample: 500
      samples_per_insert: 128     # 2 updates per env step at batch 64
      error_buffer: 3000
      max_chunk_steps: 20
      max_batch_size: 256
      max_sequence_length: 11
learner:
  batch_size: 64
  n_step: 10
  gamma: 0.99
  lambda_n: 1.0
  critic_l2: 1e-5
  critic: {hidden: [64, 64]}
  actor_lr: 1e-3
  critic_lr: 1e-3
  min_demo_fraction: 0.25
  pretrain: {steps: 1500, actor: true}
  bc: {weight: 1.0, q_filter: true}
  publish_every: 100
  checkpoint: {every_s: 0}
)");
  dds::Node node({0, c.run(), "test-observer"});
  StartCluster(c, 1);
  Observed o;
  auto success = [](const EvalTracker::Round& r) { return r.success; };
  const double wall = Watch(node, o, 150s, [&](const Observed& o) { return o.eval.Best(5, success) >= 0.8; });
  const double best = o.eval.Best(5, success);
  const double best_sparse = o.eval.Best(5, [](const EvalTracker::Round& r) { return r.sparse; });
  Report("sparse_mountaincar_ddpgfd_success", o, wall, best);
  std::cout << "best mean sparse return " << best_sparse << std::endl;
  EXPECT_EQ(c.Stop("learner"), 0) << c.Logs();
  // A random policy practically never reaches the goal in 200 steps.
  EXPECT_GE(best, 0.6) << c.Logs();
  std::filesystem::remove_all(setup.dir());
}

}  // namespace
}  // namespace apprentice::learner
