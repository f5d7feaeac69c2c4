// Targets, priorities, Q-filter and TD3 details against hand-computed values, and the agent's
// update against an independent recomputation with copies of its networks.
#include "learner/ddpgfd/targets.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/common/error.h"
#include "learner/ddpgfd/agent.h"
#include "tests/learner/test_util.h"

namespace apprentice::learner::ddpgfd {
namespace {

using learner::testing::RandomBatch;
using learner::testing::SmallPolicy;
using learner::testing::SmallSettings;

// Four sequences of at most n = 3 transitions, obs_dim = act_dim = 1.
replay::SampleBatch HandBatch() {
  replay::SampleBatch b;
  b.Resize(4, 4, 1, 1, false);
  b.lengths = {3, 2, 1, 1};
  // Observations: row k of sequence i holds 10 i + k.
  for (uint32_t i = 0; i < 4; ++i)
    for (uint32_t k = 0; k <= b.lengths[i]; ++k) b.observations[i * 4 + k] = 10.0f * i + k;
  const float r[4][3] = {{1, 2, 3}, {0.5f, 1, 0}, {2, 0, 0}, {-1, 0, 0}};
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < 3; ++k) b.rewards[i * 3 + k] = r[i][k];
  b.step_flags[1 * 3 + 1] = apprentice_msg_kStepTerminated;  // sequence 1 ends in a termination
  b.step_flags[2 * 3 + 0] = apprentice_msg_kStepTruncated;   // sequence 2: time limit, bootstraps
  b.step_flags[3 * 3 + 0] =
      apprentice_msg_kStepTerminated | apprentice_msg_kStepTruncated;  // both: no bootstrap
  for (uint32_t i = 0; i < 4; ++i) b.actions[i * 3] = 0.1f * i;
  return b;
}

TEST(Targets, GatherPicksRowOneAndTheBootstrapRow) {
  const replay::SampleBatch b = HandBatch();
  nets::Matrix obs0, act0, next;
  GatherInputs(b, true, obs0, act0, next);
  ASSERT_EQ(next.cols(), 8);
  for (int i = 0; i < 4; ++i) {
    EXPECT_FLOAT_EQ(obs0(0, i), 10.0f * i);
    EXPECT_FLOAT_EQ(act0(0, i), 0.1f * i);
    EXPECT_FLOAT_EQ(next(0, i), 10.0f * i + 1);
    EXPECT_FLOAT_EQ(next(0, 4 + i), 10.0f * i + b.lengths[i]);
  }
  GatherInputs(b, false, obs0, act0, next);
  EXPECT_EQ(next.cols(), 4);
}

TEST(Targets, OneStepAndNStepMatchHandComputedValues) {
  const replay::SampleBatch b = HandBatch();
  const float g = 0.9f;
  nets::RowVector q_next(8);
  q_next << 5, 6, 7, 8, 50, 60, 70, 80;  // Q' at row 1 (first four), at row m (last four)
  nets::RowVector y1, yn;
  ComputeTargets(b, b.rewards, g, true, q_next, y1, yn);
  // Sequence 0: m = 3, no termination.
  EXPECT_NEAR(y1[0], 1 + 0.9 * 5, 1e-5);
  EXPECT_NEAR(yn[0], 1 + 0.9 * 2 + 0.81 * 3 + 0.729 * 50, 1e-4);
  // Sequence 1: m = 2, the second step terminated: the 1-step target still bootstraps (step 0
  // did not end the episode), the n-step one does not.
  EXPECT_NEAR(y1[1], 0.5 + 0.9 * 6, 1e-5);
  EXPECT_NEAR(yn[1], 0.5 + 0.9 * 1, 1e-5);
  // Sequence 2: truncated after one step: both bootstrap from row 1.
  EXPECT_NEAR(y1[2], 2 + 0.9 * 7, 1e-5);
  EXPECT_NEAR(yn[2], 2 + 0.9 * 70, 1e-4);
  // Sequence 3: terminated and truncated: termination wins.
  EXPECT_NEAR(y1[3], -1, 1e-6);
  EXPECT_NEAR(yn[3], -1, 1e-6);
  EXPECT_FALSE(LastStepTerminated(b, 0));
  EXPECT_TRUE(LastStepTerminated(b, 1));
  EXPECT_FALSE(LastStepTerminated(b, 2));
  EXPECT_TRUE(LastStepTerminated(b, 3));
}

TEST(Targets, ShapedRewardsReplaceTheBatchRewards) {
  const replay::SampleBatch b = HandBatch();
  std::vector<float> shaped(b.rewards.size(), 0.0f);
  shaped[0] = 10;
  nets::RowVector q_next = nets::RowVector::Zero(4), y1, yn;
  ComputeTargets(b, shaped, 0.9f, false, q_next, y1, yn);
  EXPECT_FLOAT_EQ(y1[0], 10);
  EXPECT_FLOAT_EQ(y1[1], 0);
  EXPECT_THROW(ComputeTargets(b, shaped, 0.9f, true, q_next, y1, yn), Error);  // q_next too short
}

TEST(Priorities, AreDeltaSquaredPlusLambda3GradNormSquaredPlusEpsilon) {
  nets::RowVector delta_sq(3);
  delta_sq << 0.25f, 4.0f, 0.0f;
  nets::Matrix grad(2, 3);
  grad << 1, 0, 3, 2, 0, 4;
  std::vector<float> p;
  ComputePriorities(delta_sq, grad, 0.5f, 1e-3f, p);
  ASSERT_EQ(p.size(), 3u);
  EXPECT_NEAR(p[0], 0.25 + 0.5 * 5 + 1e-3, 1e-6);
  EXPECT_NEAR(p[1], 4.0 + 0 + 1e-3, 1e-6);
  EXPECT_NEAR(p[2], 0 + 0.5 * 25 + 1e-3, 1e-5);
  delta_sq[0] = std::nanf("");
  ComputePriorities(delta_sq, grad, 0.5f, 1e-3f, p);
  EXPECT_TRUE(std::isfinite(p[0]));  // never sent as NaN
}

TEST(QFilter, KeepsDemosWhoseActionTheCriticPrefers) {
  const std::vector<uint8_t> is_demo = {1, 1, 0, 1, 0};
  nets::RowVector q_demo(5), q_pi(5);
  q_demo << 2, 0, 9, 1, 9;
  q_pi << 1, 1, 0, 1, 0;
  std::vector<uint8_t> mask;
  EXPECT_EQ(QFilterMask(is_demo, q_demo, q_pi, true, mask), 1);
  EXPECT_EQ(mask, (std::vector<uint8_t>{1, 0, 0, 0, 0}));  // ties are not kept
  EXPECT_EQ(QFilterMask(is_demo, q_demo, q_pi, false, mask), 3);
  EXPECT_EQ(mask, (std::vector<uint8_t>{1, 1, 0, 1, 0}));
}

TEST(Td3, TargetSmoothingNoiseIsClippedAndActionsStayInBounds) {
  nets::Vector low(2), high(2);
  low << -1, 0;
  high << 1, 4;  // half ranges 1 and 2
  std::mt19937_64 rng(3);
  nets::Matrix a = nets::Matrix::Zero(2, 4000);
  a.row(1).setConstant(2.0f);
  const nets::Matrix before = a;
  SmoothTargetActions(a, low, high, 5.0f, 0.25f, rng);  // σ huge: almost every draw is clipped
  const nets::Matrix noise = a - before;
  EXPECT_LE(noise.row(0).cwiseAbs().maxCoeff(), 0.25f + 1e-6f);
  EXPECT_LE(noise.row(1).cwiseAbs().maxCoeff(), 0.5f + 1e-6f);
  EXPECT_NEAR(noise.row(1).cwiseAbs().maxCoeff(), 0.5f, 1e-6f);
  nets::Matrix edge = nets::Matrix::Constant(2, 1000, 1.0f);
  edge.row(1).setConstant(4.0f);
  SmoothTargetActions(edge, low, high, 0.5f, 0.5f, rng);
  EXPECT_LE(edge.row(0).maxCoeff(), 1.0f);
  EXPECT_LE(edge.row(1).maxCoeff(), 4.0f);
  EXPECT_LT(edge.row(0).minCoeff(), 1.0f);
}

// Q(s, a) for one column, with a copy of a critic.
float QAt(nets::QCritic critic, const nets::Vector& s, const nets::Vector& a) {
  return critic.Forward(s, a)[0];
}

TEST(Agent, PrioritiesMatchAnIndependentRecomputation) {
  const uint32_t B = 16, L = 4, od = 3, ad = 2;
  DdpgfdSettings s = SmallSettings();
  DdpgfdAgent agent(s, SmallPolicy(od, ad), 7);
  const replay::SampleBatch batch = RandomBatch(B, L, od, ad, 11);
  // Copies before the update: targets come from the target nets, δ from the critic before its
  // step, ∇aQ from the stepped critic at the policy's (pre-step) action.
  nets::DeterministicPolicy policy = agent.policy(), target_policy = agent.target_policy();
  nets::QCritic critic = agent.critic(), target_critic = agent.target_critic();
  const UpdateReport report = agent.Update(batch, UpdateMode::kTrain);
  ASSERT_TRUE(report.finite);
  nets::QCritic critic_after = agent.critic();
  nets::Matrix obs0, act0, next;
  GatherInputs(batch, true, obs0, act0, next);
  const nets::Matrix a_next = target_policy.Forward(next);
  const nets::RowVector q_next = target_critic.Forward(next, a_next);
  nets::RowVector y1, yn;
  ComputeTargets(batch, batch.rewards, s.gamma, true, q_next, y1, yn);
  const nets::Matrix a_pi = policy.Forward(obs0);
  double loss1 = 0;
  for (uint32_t b = 0; b < B; ++b) {
    const float q = QAt(critic, obs0.col(b), act0.col(b));
    const double d1 = q - y1[b], dn = q - yn[b];
    loss1 += batch.importance_weights[b] * d1 * d1 / B;
    // Central differences of the stepped critic in each action dimension.
    double grad_sq = 0;
    for (uint32_t j = 0; j < ad; ++j) {
      nets::Vector hi = a_pi.col(b), lo = a_pi.col(b);
      const float h = 1e-2f;
      hi[j] += h;
      lo[j] -= h;
      const double g =
          (QAt(critic_after, obs0.col(b), hi) - QAt(critic_after, obs0.col(b), lo)) / (2 * h);
      grad_sq += g * g;
    }
    const double expected =
        d1 * d1 + s.lambda_n * dn * dn + s.lambda_grad * grad_sq + s.priority_epsilon;
    EXPECT_NEAR(agent.priorities()[b], expected, 2e-3 * (1 + expected)) << "sequence " << b;
  }
  EXPECT_NEAR(report.critic_loss_1, loss1, 1e-4 * (1 + loss1));
}

// The Q statistics split by the samples' origin: Q(s, a) of demonstration and agent samples from
// the critic before its step, Q(s, π(s)) of the agent samples from the stepped critic (the one
// the actor follows), each checked against a recomputation with copies of the networks.
TEST(Agent, QStatisticsSplitDemonstrationAndAgentSamples) {
  const uint32_t B = 16, L = 4, od = 3, ad = 2;
  DdpgfdAgent agent(SmallSettings(), SmallPolicy(od, ad), 7);
  replay::SampleBatch batch = RandomBatch(B, L, od, ad, 21);
  for (uint32_t b = 0; b < B; ++b) batch.is_demo[b] = b % 4 == 0 ? 1 : 0;
  nets::DeterministicPolicy policy = agent.policy();
  const nets::QCritic critic = agent.critic();
  const UpdateReport r = agent.Update(batch, UpdateMode::kTrain);
  ASSERT_TRUE(r.finite);
  nets::Matrix obs0, act0, next;
  GatherInputs(batch, true, obs0, act0, next);
  const nets::Matrix a_pi = policy.Forward(obs0);
  double q_demo = 0, q_agent = 0, q_pi = 0;
  for (uint32_t b = 0; b < B; ++b) {
    if (batch.is_demo[b]) {
      q_demo += QAt(critic, obs0.col(b), act0.col(b)) / 4.0;
    } else {
      q_agent += QAt(critic, obs0.col(b), act0.col(b)) / 12.0;
      q_pi += QAt(agent.critic(), obs0.col(b), a_pi.col(b)) / 12.0;
    }
  }
  EXPECT_TRUE(r.has_demo && r.has_agent);
  EXPECT_NEAR(r.mean_q_demo, q_demo, 1e-5 * (1 + std::abs(q_demo)));
  EXPECT_NEAR(r.mean_q_agent, q_agent, 1e-5 * (1 + std::abs(q_agent)));
  EXPECT_NEAR(r.mean_q_pi_agent, q_pi, 1e-5 * (1 + std::abs(q_pi)));
  EXPECT_NEAR(r.mean_q, (4 * q_demo + 12 * q_agent) / 16, 1e-5 * (1 + std::abs(r.mean_q)));
  std::fill(batch.is_demo.begin(), batch.is_demo.end(), 0);
  EXPECT_FALSE(agent.Update(batch, UpdateMode::kTrain).has_demo);
}

TEST(Agent, TwinCriticsTakeTheMinimumOfBothTargets) {
  const uint32_t B = 16, L = 2, od = 3, ad = 2;
  DdpgfdSettings s = SmallSettings();
  s.n_step = 1;
  s.lambda_n = 0;
  s.td3.twin_critics = true;
  s.td3.target_noise = 0;  // deterministic targets for the check
  s.use_importance_weights = false;
  DdpgfdAgent agent(s, SmallPolicy(od, ad), 5);
  const replay::SampleBatch batch = RandomBatch(B, L, od, ad, 2);
  nets::DeterministicPolicy target_policy = agent.target_policy();
  nets::QCritic critic = agent.critic(), t1 = agent.target_critic(), t2 = agent.target_critic2();
  const UpdateReport report = agent.Update(batch, UpdateMode::kTrain);
  nets::Matrix obs0, act0, next;
  GatherInputs(batch, false, obs0, act0, next);
  const nets::Matrix a_next = target_policy.Forward(next);
  const nets::RowVector q1 = t1.Forward(next, a_next), q2 = t2.Forward(next, a_next);
  ASSERT_GT((q1 - q2).cwiseAbs().maxCoeff(), 1e-4f);  // the two critics do differ
  double with_min = 0, with_first = 0;
  for (uint32_t b = 0; b < B; ++b) {
    const bool term = LastStepTerminated(batch, b);
    const float q = QAt(critic, obs0.col(b), act0.col(b));
    const float r = batch.rewards[b];
    const double y_min = r + (term ? 0 : s.gamma * std::min(q1[b], q2[b]));
    const double y_first = r + (term ? 0 : s.gamma * q1[b]);
    with_min += (q - y_min) * (q - y_min) / B;
    with_first += (q - y_first) * (q - y_first) / B;
  }
  EXPECT_NEAR(report.critic_loss_1, with_min, 1e-5 * (1 + with_min));
  EXPECT_GT(std::abs(report.critic_loss_1 - with_first), 1e-6);
}

// The twin critics' shares of an update on two threads (parallel_critics) give the same networks
// as one after the other: the same arithmetic, only on two cores. (Compared within this run, to
// 1e-6: a shared scratch buffer or a race would differ by far more.)
TEST(Agent, ParallelCriticsMakeTheSameUpdatesAsSequentialOnes) {
  // Networks and batch large enough that the two threads' shares really overlap in time.
  const uint32_t B = 256, L = 4, od = 5, ad = 2;
  DdpgfdSettings s = SmallSettings();
  s.n_step = 3;
  s.critic_hidden = {128, 128};
  s.td3.twin_critics = true;
  s.td3.target_noise = 0.2f;
  s.td3.policy_delay = 2;
  s.bc_weight = 1.0f;
  DdpgfdSettings sequential = s;
  sequential.parallel_critics = false;
  s.parallel_critics = true;
  DdpgfdAgent a(s, SmallPolicy(od, ad, {64, 64}), 11),
      b(sequential, SmallPolicy(od, ad, {64, 64}), 11);
  for (uint64_t i = 0; i < 20; ++i) {
    const replay::SampleBatch batch = RandomBatch(B, L, od, ad, 100 + i);
    const UpdateReport ra = a.Update(batch, UpdateMode::kTrain);
    const UpdateReport rb = b.Update(batch, UpdateMode::kTrain);
    ASSERT_TRUE(ra.finite);
    EXPECT_NEAR(ra.critic_loss, rb.critic_loss, 1e-6 * (1 + std::abs(rb.critic_loss))) << i;
    ASSERT_EQ(a.priorities().size(), b.priorities().size());
    for (size_t k = 0; k < a.priorities().size(); ++k)
      EXPECT_NEAR(a.priorities()[k], b.priorities()[k], 1e-6f * (1 + b.priorities()[k])) << i;
  }
  const auto apart = [](const nets::Parameters& x, const nets::Parameters& y) {
    return (x.values() - y.values()).cwiseAbs().maxCoeff();
  };
  EXPECT_LE(apart(a.critic().parameters(), b.critic().parameters()), 1e-6f);
  EXPECT_LE(apart(a.critic2().parameters(), b.critic2().parameters()), 1e-6f);
  EXPECT_LE(apart(a.target_critic2().parameters(), b.target_critic2().parameters()), 1e-6f);
  EXPECT_LE(apart(a.policy().parameters(), b.policy().parameters()), 1e-6f);
}

TEST(Agent, DelayedActorUpdatesStepThePolicyEveryDUpdates) {
  DdpgfdSettings s = SmallSettings();
  s.td3.policy_delay = 3;
  DdpgfdAgent agent(s, SmallPolicy(3, 2), 1);
  const replay::SampleBatch batch = RandomBatch(16, 4, 3, 2, 9);
  std::vector<bool> stepped;
  for (int i = 0; i < 6; ++i) {
    const nets::Vector before = agent.policy().parameters().values();
    const nets::Vector target_before = agent.target_policy().parameters().values();
    const bool updated = agent.Update(batch, UpdateMode::kTrain).actor_updated;
    stepped.push_back(updated);
    const bool changed = (agent.policy().parameters().values() - before).norm() > 0;
    const bool target_changed =
        (agent.target_policy().parameters().values() - target_before).norm() > 0;
    EXPECT_EQ(changed, updated) << "update " << i;
    EXPECT_EQ(target_changed, updated) << "update " << i;
  }
  EXPECT_EQ(stepped, (std::vector<bool>{true, false, false, true, false, false}));
  EXPECT_EQ(agent.actor_updates(), 2u);
}

TEST(Agent, CriticPretrainingLeavesThePolicyAlone) {
  DdpgfdAgent agent(SmallSettings(), SmallPolicy(3, 2), 1);
  const replay::SampleBatch batch = RandomBatch(16, 4, 3, 2, 4);
  const nets::Vector policy = agent.policy().parameters().values();
  const nets::Vector critic = agent.critic().parameters().values();
  const UpdateReport r = agent.Update(batch, UpdateMode::kPretrainCritic);
  EXPECT_FALSE(r.actor_updated);
  EXPECT_EQ((agent.policy().parameters().values() - policy).norm(), 0.0f);
  EXPECT_GT((agent.critic().parameters().values() - critic).norm(), 0.0f);
  EXPECT_EQ(agent.priorities().size(), 16u);
}

TEST(Agent, BehaviourCloningPullsThePolicyToTheDemoActions) {
  DdpgfdSettings s = SmallSettings();
  s.bc_weight = 10.0f;
  s.q_filter = false;
  s.actor_lr = 3e-3f;
  DdpgfdAgent agent(s, SmallPolicy(3, 2), 1);
  replay::SampleBatch batch = RandomBatch(16, 4, 3, 2, 4);
  std::fill(batch.is_demo.begin(), batch.is_demo.end(), 1);
  auto bc_error = [&] {
    nets::Matrix obs0, act0, next;
    GatherInputs(batch, false, obs0, act0, next);
    nets::DeterministicPolicy p = agent.policy();
    return (p.Forward(obs0) - act0).squaredNorm() / 16;
  };
  const double before = bc_error();
  UpdateReport r;
  for (int i = 0; i < 400; ++i) r = agent.Update(batch, UpdateMode::kPretrainBoth);
  EXPECT_LT(bc_error(), 0.25 * before);
  EXPECT_DOUBLE_EQ(r.q_filter_kept, 1.0);  // the filter is off: every demo is cloned
  EXPECT_DOUBLE_EQ(r.demo_fraction, 1.0);
  EXPECT_GT(r.bc_loss, 0.0);
}

TEST(Agent, QFilterDropsDemosTheCriticRanksBelowThePolicy) {
  DdpgfdSettings s = SmallSettings();
  s.bc_weight = 1.0f;
  s.q_filter = true;
  DdpgfdAgent agent(s, SmallPolicy(3, 2), 1);
  replay::SampleBatch batch = RandomBatch(64, 4, 3, 2, 8);
  std::fill(batch.is_demo.begin(), batch.is_demo.end(), 1);
  const UpdateReport r = agent.Update(batch, UpdateMode::kTrain);
  // A random critic prefers the demo action for some samples and not for others.
  EXPECT_GT(r.q_filter_kept, 0.0);
  EXPECT_LT(r.q_filter_kept, 1.0);
}

// With twin critics, bc.q_filter_twin_min judges the demo and the policy action by min(Q1, Q2)
// (the stepped critics, at the policy's action before its step); without it, by Q1 alone.
TEST(Agent, QFilterWithTwinMinComparesThePessimisticEstimates) {
  for (bool twin_min : {false, true}) {
    DdpgfdSettings s = SmallSettings();
    s.bc_weight = 1.0f;
    s.q_filter = true;
    s.q_filter_twin_min = twin_min;
    s.td3.twin_critics = true;
    s.td3.policy_delay = 1;
    DdpgfdAgent agent(s, SmallPolicy(3, 2), 5);
    replay::SampleBatch batch = RandomBatch(64, 4, 3, 2, 9);
    std::fill(batch.is_demo.begin(), batch.is_demo.end(), 1);
    nets::DeterministicPolicy policy = agent.policy();
    const UpdateReport r = agent.Update(batch, UpdateMode::kTrain);
    ASSERT_TRUE(r.actor_updated);
    nets::Matrix obs0, act0, next;
    GatherInputs(batch, false, obs0, act0, next);
    const nets::Matrix a_pi = policy.Forward(obs0);
    nets::QCritic q1 = agent.critic(), q2 = agent.critic2();
    const nets::RowVector q1_demo = q1.Forward(obs0, act0), q1_pi = q1.Forward(obs0, a_pi);
    const nets::RowVector q2_demo = q2.Forward(obs0, act0), q2_pi = q2.Forward(obs0, a_pi);
    int expected = 0;
    for (int b = 0; b < 64; ++b) {
      const float demo = twin_min ? std::min(q1_demo[b], q2_demo[b]) : q1_demo[b];
      const float pi = twin_min ? std::min(q1_pi[b], q2_pi[b]) : q1_pi[b];
      expected += demo > pi ? 1 : 0;
    }
    EXPECT_NEAR(r.q_filter_kept, expected / 64.0, 1.5 / 64) << "twin_min " << twin_min;
  }
}

TEST(Agent, RejectsBatchesOfOtherDimensions) {
  DdpgfdAgent agent(SmallSettings(), SmallPolicy(3, 2), 1);
  EXPECT_THROW(agent.Update(RandomBatch(8, 4, 4, 2, 1), UpdateMode::kTrain), Error);
}

TEST(Agent, NormalisesObservationsWhenThePolicyDoes) {
  policy::PolicyConfig p = SmallPolicy(3, 2);
  p.normalise_observations = true;
  DdpgfdAgent agent(SmallSettings(), p, 1);
  ASSERT_NE(agent.normaliser(), nullptr);
  agent.Update(RandomBatch(16, 4, 3, 2, 1), UpdateMode::kTrain);
  EXPECT_EQ(agent.normaliser()->count(), 16.0);
  DdpgfdAgent plain(SmallSettings(), SmallPolicy(3, 2), 1);
  EXPECT_EQ(plain.normaliser(), nullptr);
}

}  // namespace
}  // namespace apprentice::learner::ddpgfd
