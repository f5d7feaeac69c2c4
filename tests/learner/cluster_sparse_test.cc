// DDPGfD over the real cluster on mountaincar-sparse1 (+1 only at the goal, 200 steps) with a
// small scripted demonstration file made here: the evaluation must reach the goal. A random
// policy practically never does.
#include "core/demos/writer.h"
#include "core/envs/registry.h"
#include <gtest/gtest.h>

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
      samples_per_insert: 0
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
  testing::StartCluster(c, 1);
  Observed o;
  auto success = [](const EvalTracker::Round& r) { return r.success; };
  const double wall = testing::Watch(node, o, 200s, [&](const Observed& o) { return o.eval.Best(5, success) >= 0.8; });
  const double best = o.eval.Best(5, success);
  const double best_sparse = o.eval.Best(5, [](const EvalTracker::Round& r) { return r.sparse; });
  testing::Report("sparse_mountaincar_ddpgfd_success", o, wall, best);
  std::cout << "best mean sparse return " << best_sparse << std::endl;
  EXPECT_EQ(c.Stop("learner"), 0) << c.Logs();
  // A random policy practically never reaches the goal in 200 steps.
  EXPECT_GE(best, 0.6) << c.Logs();
  std::filesystem::remove_all(setup.dir());
}

}  // namespace
}  // namespace apprentice::learner
