// The first complete loop over the REAL multi-process cluster: apprentice-replay-server,
// apprentice-actor, the evaluator (apprentice-actor --eval) and apprentice-learner as child
// processes on loopback DDS with a unique run id. TD3 on dense InvertedPendulum: the evaluation
// return must rise far above the initial/random policy's (2 to 10). Prints the figures (returns,
// env steps, wall time, updates/s).
#include <gtest/gtest.h>

#include "tests/learner/cluster_run.h"

namespace apprentice::learner {
namespace {

using namespace std::chrono_literals;
using testing::Cluster;
using testing::EvalTracker;
using testing::Observed;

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
      samples_per_insert: 128       # 1 update per env step (batch 128), as the shipped configs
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
  testing::RunObserver observer(node);
  testing::StartCluster(c, 1);
  Observed o;
  // Stops at return 500 (15–20 s here); the long cap is for a loaded machine, where the
  // learner gets fewer updates per second of wall clock.
  const double wall = testing::Watch(observer, o, 240s, [](const Observed& o) {
    return o.eval.Best(3, [](const EvalTracker::Round& r) { return r.dense; }) >= 500;
  });
  const double best = o.eval.Best(3, [](const EvalTracker::Round& r) { return r.dense; });
  testing::Report("dense_inverted_pendulum_td3", o, wall, best);
  testing::PrintRounds(o);
  EXPECT_EQ(c.Stop("learner"), 0) << c.Logs();
  EXPECT_TRUE(std::filesystem::exists(c.dir() / "checkpoints" / "learner.ckpt"));
  // The goal itself: random actions keep the pole up for about 5–10 steps, and 500 of the
  // 1000 steps is far beyond what anything but a learned policy holds. Measured on a loaded
  // 2-core machine (learner_cluster_dense_test, 4 runs): the run stopped at best rounds of
  // 1000, 1000, 797 and 1000 after 15.1, 17.4, 17.8 and 18.0 s (18.0k–22.3k env steps), while
  // the first policies (v1–v11) held 2 to 8 steps; the 240 s cap is more than 10 times that.
  EXPECT_GE(best, 500.0) << c.Logs();
  EXPECT_GT(o.policy_version, 1u);
}

}  // namespace
}  // namespace apprentice::learner
