#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <vector>

#include "core/common/checksummed_file.h"
#include "core/common/error.h"
#include "core/envs/registry.h"
#include "core/nets/losses.h"
#include "core/policy/policy_config.h"
#include "learner/algorithms.h"
#include "learner/pofd/agent.h"
#include "learner/pofd/rollout.h"
#include "learner/pofd/settings.h"
#include "tests/pofd/demo_util.h"

namespace apprentice::learner::pofd {
namespace {

using replay::step_flags::kFirst;
using replay::step_flags::kTerminated;
using replay::step_flags::kTruncated;

// A hand-made chunk of one env: obs are 1-d (obs[t] = t), rewards given, flags given; boundaries
// at every episode end and at the last step, with bootstrap observations 100 + t.
struct Chunk {
  std::vector<float> obs, act, rew, dense, logp, boot;
  std::vector<uint8_t> flags;
  std::vector<uint32_t> bounds;
  replay::ChunkView View(std::string_view stream, uint64_t episode) const {
    replay::ChunkView v;
    v.sender_id = stream;
    v.episode_id = episode;
    v.policy_version = 1;
    v.num_steps = static_cast<uint32_t>(rew.size());
    v.observations = obs;
    v.actions = act;
    v.rewards = rew;
    v.dense_rewards = dense;
    v.behaviour_log_probs = logp;
    v.step_flags = flags;
    v.boundary_steps = bounds;
    v.boundary_next_observations = boot;
    return v;
  }
};

Chunk MakeChunk(float first_obs, std::vector<float> rewards, std::vector<uint8_t> flags) {
  Chunk c;
  const size_t t = rewards.size();
  for (size_t i = 0; i < t; ++i) {
    c.obs.push_back(first_obs + static_cast<float>(i));
    c.act.push_back(0.0f);
    c.logp.push_back(0.0f);
    c.dense.push_back(rewards[i]);
    const bool ends = (flags[i] & (kTerminated | kTruncated)) != 0;
    if (ends || i + 1 == t) {
      c.bounds.push_back(static_cast<uint32_t>(i));
      c.boot.push_back(ends ? 1000.0f + first_obs + i
                            : first_obs + static_cast<float>(i) + 1);  // next obs
    }
  }
  c.rew = std::move(rewards);
  c.flags = std::move(flags);
  return c;
}

TEST(Gae, MatchesAHandComputedRecursionWithTerminationTruncationAndLinks) {
  RolloutBatch batch(1, 1);
  // Chunk A: steps 0..2 of an episode that goes on; chunk B continues it (first obs 3 = A's last
  // next obs) and terminates at its step 1; then a new episode that is truncated at step 2 of B.
  const Chunk a = MakeChunk(0, {1, 0, 0}, {kFirst, 0, 0});
  const Chunk b = MakeChunk(3, {0, 2, 0, 1}, {0, kTerminated, kFirst, kTruncated});
  batch.Append(a.View("actor-0", 7));
  batch.Append(b.View("actor-0", 7));
  ASSERT_EQ(batch.size(), 7u);
  EXPECT_EQ(batch.links(), 1u);
  // V(s) = 0.1 · obs for the batch's observations, V(bootstrap) = 0.1 · that obs too.
  std::vector<float> values, boot;
  for (size_t i = 0; i < batch.size(); ++i)
    values.push_back(0.1f * batch.obs()(0, static_cast<Eigen::Index>(i)));
  for (Eigen::Index i = 0; i < batch.bootstrap_obs().cols(); ++i)
    boot.push_back(0.1f * batch.bootstrap_obs()(0, i));
  const float g = 0.9f, l = 0.8f;
  std::vector<float> adv, ret;
  ComputeGae(batch, batch.rewards(), values, boot, g, l, adv, ret);
  // By hand. Steps: 0,1,2 (A), 3,4 (B, terminates at 4), 5,6 (new episode, truncated at 6).
  const double v[7] = {0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6};
  const double r[7] = {1, 0, 0, 0, 2, 0, 1};
  double d[7];
  d[6] = r[6] + g * (0.1 * (1000 + 3 + 3)) - v[6];  // truncated: bootstrap from the final obs
  d[5] = r[5] + g * v[6] - v[5];
  d[4] = r[4] - v[4];  // terminated: no bootstrap
  d[3] = r[3] + g * v[4] - v[3];
  d[2] = r[2] + g * (0.1 * 3) - v[2];  // chunk edge: V(next obs) = V(3)
  d[1] = r[1] + g * v[2] - v[1];
  d[0] = r[0] + g * v[1] - v[0];
  double e[7];
  e[6] = d[6];
  e[5] = d[5] + g * l * e[6];
  e[4] = d[4];
  e[3] = d[3] + g * l * e[4];
  e[2] = d[2] + g * l * e[3];  // linked across the chunk edge
  e[1] = d[1] + g * l * e[2];
  e[0] = d[0] + g * l * e[1];
  for (int i = 0; i < 7; ++i) {
    EXPECT_NEAR(adv[i], e[i], 1e-5) << i;
    EXPECT_NEAR(ret[i], e[i] + v[i], 1e-5) << i;
  }
}

TEST(Gae, DoesNotLinkChunksOfAnotherEpisodeOrStateOrStream) {
  RolloutBatch batch(1, 1);
  const Chunk a = MakeChunk(0, {0, 0}, {kFirst, 0});
  batch.Append(a.View("actor-0", 1));
  batch.Append(MakeChunk(2, {0, 0}, {0, 0}).View("actor-1", 1));   // another stream
  batch.Append(MakeChunk(9, {0, 0}, {0, 0}).View("actor-0", 1));   // not the state a ended in
  batch.Append(MakeChunk(11, {0, 0}, {0, 0}).View("actor-0", 2));  // another episode
  EXPECT_EQ(batch.links(), 0u);
  for (int64_t c : {batch.continuation()[1], batch.continuation()[3], batch.continuation()[5]})
    EXPECT_EQ(c, -1);
}

Config BaseConfig(const std::string& algorithm, const std::string& extra = "") {
  return Config::FromString("task: {name: cartpole}\nalgorithm: " + algorithm + "\n" + extra,
                            "test.yaml");
}

TEST(Settings, AlgorithmDefaultsAndErrors) {
  EXPECT_EQ(ReadOnPolicySettings(BaseConfig("ppo")).optimiser, Optimiser::kPpo);
  EXPECT_EQ(ReadOnPolicySettings(BaseConfig("trpo")).optimiser, Optimiser::kTrpo);
  EXPECT_EQ(ReadOnPolicySettings(BaseConfig("pofd-trpo")).optimiser, Optimiser::kTrpo);
  const auto pofd = ReadOnPolicySettings(BaseConfig("pofd-ppo"));
  EXPECT_TRUE(pofd.uses_discriminator());
  EXPECT_FLOAT_EQ(pofd.shaping.At(0).lambda1, 0.1f);
  EXPECT_FALSE(ReadOnPolicySettings(BaseConfig("ppo")).uses_discriminator());
  EXPECT_FALSE(ReadOnPolicySettings(BaseConfig("trpo")).uses_discriminator());
  const auto gail = ReadOnPolicySettings(BaseConfig("gail"));
  EXPECT_FLOAT_EQ(gail.shaping.env_weight, 0.0f);
  EXPECT_TRUE(gail.uses_discriminator());
  const auto trpo = ReadOnPolicySettings(BaseConfig("trpo"));
  EXPECT_FLOAT_EQ(trpo.trpo.max_kl, 0.01f);
  EXPECT_EQ(trpo.trpo.cg_iters, 10);
  EXPECT_FLOAT_EQ(trpo.trpo.cg_damping, 0.1f);
  EXPECT_THROW(ReadOnPolicySettings(BaseConfig("ddpgfd")), Error);
  EXPECT_THROW(ReadOnPolicySettings(BaseConfig("bc")), Error);  // no demos.path
  EXPECT_THROW(ReadOnPolicySettings(BaseConfig("ppo", "learner: {gamma: 1.5}")), Error);
  EXPECT_THROW(ReadOnPolicySettings(BaseConfig("ppo", "learner: {optimiser: sgd}")), Error);
  EXPECT_THROW(ReadOnPolicySettings(BaseConfig("pofd-ppo", "learner: {discriminator: local}")),
               Error);
  try {
    ReadOnPolicySettings(BaseConfig("trpo", "learner: {trpo: {max_kl: -1}}"));
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("learner.trpo.max_kl"), std::string::npos) << e.what();
  }
}

// A random on-policy batch of `task` from the agent's own (initial) policy, with synthetic rewards.
RolloutBatch RandomBatch(OnPolicyAgent& agent, int steps, uint64_t seed) {
  const int n = agent.policy().obs_dim(), m = agent.policy().act_dim();
  std::mt19937_64 rng(seed);
  std::normal_distribution<float> normal(0, 1);
  Chunk c;
  nets::Matrix obs(n, steps);
  for (int i = 0; i < obs.size(); ++i) obs.data()[i] = normal(rng);
  agent.policy().Forward(obs);
  nets::Matrix act;
  agent.policy().Sample(rng, act);
  nets::RowVector logp;
  agent.policy().LogProb(act, logp);
  c.obs.assign(obs.data(), obs.data() + obs.size());
  c.act.assign(act.data(), act.data() + act.size());
  c.logp.assign(logp.data(), logp.data() + logp.size());
  for (int t = 0; t < steps; ++t) {
    // Reward for actions near 0.5 · obs[0]: a learnable direction.
    c.rew.push_back(-std::abs(act(0, t) - 0.5f * obs(0, t)));
    c.flags.push_back(t % 50 == 0 ? kFirst : (t % 50 == 49 ? kTruncated : 0));
    if (t % 50 == 49 || t + 1 == steps) {
      c.bounds.push_back(static_cast<uint32_t>(t));
      for (int i = 0; i < n; ++i) c.boot.push_back(normal(rng));
    }
  }
  c.dense = c.rew;
  RolloutBatch batch(n, m);
  batch.Append(c.View("test", 0));
  return batch;
}

TEST(Trpo, StepSatisfiesTheKlBoundAndImprovesTheSurrogate) {
  const Config config = Config::FromString(
      "task: {name: inverted-double-pendulum}\nalgorithm: trpo\npolicy: {normalise_observations: "
      "false}\n"
      "learner: {value: {epochs: 1}}",
      "t");
  const auto spec = envs::MakeEnv("inverted-double-pendulum")->spec();
  const OnPolicySettings s = ReadOnPolicySettings(config);
  for (uint64_t seed : {1u, 2u, 3u}) {
    OnPolicyAgent agent(s, policy::ReadPolicyConfig(config, spec), seed);
    RolloutBatch batch = RandomBatch(agent, 1000, seed);
    // The policy before the step, on the batch.
    nets::Matrix obs = batch.obs();
    agent.policy().Forward(obs);
    const nets::Matrix mean_old = agent.policy().mean(), log_std_old = agent.policy().log_std();
    const nets::Vector before = agent.policy().parameters().values();
    const UpdateReport r = agent.Update(batch);
    ASSERT_TRUE(r.finite);
    ASSERT_TRUE(r.step_accepted) << "seed " << seed << ": line search took no step";
    EXPECT_GT(r.improvement, 0.0);
    EXPECT_GT(r.expected_improvement, 0.0);
    agent.policy().Forward(obs);
    nets::RowVector kl;
    nets::DiagGaussianKl(mean_old, log_std_old, agent.policy().mean(), agent.policy().log_std(),
                         kl);
    const double mean_kl = kl.mean();
    EXPECT_LE(mean_kl, s.trpo.max_kl * (1 + 1e-3)) << "seed " << seed;
    EXPECT_NEAR(mean_kl, r.kl, 1e-6);
    // Not a trivially tiny step: the natural-gradient step is sized to the KL radius.
    EXPECT_GT(mean_kl, s.trpo.max_kl * 0.01) << "seed " << seed;
    EXPECT_GT((agent.policy().parameters().values() - before).norm(), 0.0f);
  }
}

TEST(Trpo, TighterRadiusGivesSmallerSteps) {
  const auto spec = envs::MakeEnv("inverted-double-pendulum")->spec();
  double kls[2];
  int i = 0;
  for (const char* kl : {"0.01", "0.0001"}) {
    const Config config =
        Config::FromString(std::string("task: {name: inverted-double-pendulum}\nalgorithm: trpo\n"
                                       "learner: {trpo: {max_kl: ") +
                               kl + "}}",
                           "t");
    OnPolicyAgent agent(ReadOnPolicySettings(config), policy::ReadPolicyConfig(config, spec), 5);
    RolloutBatch batch = RandomBatch(agent, 800, 5);
    const UpdateReport r = agent.Update(batch);
    EXPECT_LE(r.kl, std::stod(kl) * (1 + 1e-3));
    kls[i++] = r.kl;
  }
  EXPECT_LT(kls[1], kls[0]);
}

TEST(Ppo, ClippedUpdatesMoveThePolicyTowardsHigherAdvantage) {
  // Reward −|a − obs0/2| per step, no discounting (γ → 0, λ 0): A_t ≈ r_t − V(s_t), a contextual
  // bandit. Fresh on-policy batches from the current policy each iteration.
  const Config config = Config::FromString(
      "task: {name: inverted-double-pendulum}\nalgorithm: ppo\npolicy: {normalise_observations: "
      "false}\n"
      "learner: {gamma: 0.01, gae_lambda: 0.0}",
      "t");
  const auto spec = envs::MakeEnv("inverted-double-pendulum")->spec();
  OnPolicyAgent agent(ReadOnPolicySettings(config), policy::ReadPolicyConfig(config, spec), 3);
  RolloutBatch probe = RandomBatch(agent, 2000, 99);
  auto mean_abs_error = [&]() {
    nets::Matrix obs = probe.obs();
    agent.policy().Forward(obs);
    return (agent.policy().mean().row(0) - 0.5f * obs.row(0)).cwiseAbs().mean();
  };
  const float before = mean_abs_error();
  for (int i = 0; i < 8; ++i) {
    RolloutBatch batch = RandomBatch(agent, 2000, 10 + i);
    const UpdateReport r = agent.Update(batch);
    ASSERT_TRUE(r.finite);
    EXPECT_LE(r.clip_fraction, 1.0);
    EXPECT_EQ(r.epochs, 10);
  }
  EXPECT_LT(mean_abs_error(), 0.5f * before);
}

TEST(Bc, LearnsTheDemonstratedActions) {
  const demos::DemoDataset demo = pofd_testing::ScriptedCartPole("cartpole", 2, 0.0, 4);
  const auto spec = envs::MakeEnv("cartpole")->spec();
  const Config config =
      Config::FromString("task: {name: cartpole}\nalgorithm: bc\ndemos: {path: unused.h5}", "t");
  OnPolicyAgent agent(ReadOnPolicySettings(config), policy::ReadPolicyConfig(config, spec), 1);
  agent.SetDemonstrations(demo);
  const double first = agent.BcUpdate(1).policy_loss;
  UpdateReport r;
  for (int i = 0; i < 10; ++i) r = agent.BcUpdate(200);
  EXPECT_LT(r.policy_loss, first - 0.5);
  // The mean action has the demonstrated sign on most demonstration states.
  nets::Matrix obs =
      nets::ConstMatrixMap(demo.observations.data(), 4, static_cast<Eigen::Index>(demo.size()));
  nets::Matrix norm;
  agent.normaliser().Normalise(obs, norm);
  agent.policy().Forward(norm);
  int agree = 0;
  for (size_t i = 0; i < demo.size(); ++i)
    agree += (agent.policy().mean()(0, i) > 0) == (demo.actions[i] > 0);
  EXPECT_GT(agree, static_cast<int>(0.9 * demo.size()));
}

TEST(Agent, StateRoundTrips) {
  const Config config = BaseConfig("ppo");
  const auto spec = envs::MakeEnv("cartpole")->spec();
  const auto s = ReadOnPolicySettings(config);
  OnPolicyAgent a(s, policy::ReadPolicyConfig(config, spec), 1),
      b(s, policy::ReadPolicyConfig(config, spec), 2);
  RolloutBatch batch = RandomBatch(a, 256, 1);
  a.Update(batch);
  a.ObserveBatch(batch);
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("pofd-agent-" + std::to_string(getpid()) + ".ckpt"))
                               .string();
  CheckpointWriter w;
  a.Save(w);
  w.WriteTo(path);
  b.Load(CheckpointReader::ReadFrom(path));
  EXPECT_EQ(a.policy().parameters().values(), b.policy().parameters().values());
  EXPECT_EQ(a.value().parameters().values(), b.value().parameters().values());
  EXPECT_EQ(a.updates(), b.updates());
  EXPECT_DOUBLE_EQ(a.normaliser().count(), b.normaliser().count());
  // A damaged file is refused by the container; a checkpoint without the agent's records (an
  // empty one) is refused by the agent.
  std::string bytes = ReadWholeFile(path);
  bytes[bytes.size() / 2] ^= 0x5a;
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
  EXPECT_THROW(CheckpointReader::ReadFrom(path), Error);
  CheckpointWriter{}.WriteTo(path);
  EXPECT_THROW(b.Load(CheckpointReader::ReadFrom(path)), Error);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace apprentice::learner::pofd

namespace apprentice::learner::pofd {
namespace {

TEST(Configs, EveryOnPolicyConfigOfTheRepositoryReads) {
  const char* src = std::getenv("APPRENTICE_SOURCE_DIR");
  ASSERT_NE(src, nullptr);
  int read = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(std::filesystem::path(src) / "configs")) {
    const std::string name = entry.path().filename().string();
    if (entry.path().extension() != ".yaml") continue;
    const Config c = Config::LoadFile(entry.path().string());
    const AlgorithmEntry* algorithm = FindAlgorithm(c.Get<std::string>("algorithm", ""));
    if (algorithm == nullptr || algorithm->family != Family::kOnPolicyRollouts) continue;
    const OnPolicySettings s = ReadOnPolicySettings(c);
    EXPECT_EQ(s.algorithm, c.Get<std::string>("algorithm")) << name;
    const auto spec = envs::MakeEnv(c.Get<std::string>("task.name"), c.Section("task"))->spec();
    EXPECT_EQ(policy::ReadPolicyConfig(c, spec).kind, policy::PolicyKind::kGaussian) << name;
    ++read;
  }
  EXPECT_GE(read, 12);
}

}  // namespace
}  // namespace apprentice::learner::pofd
