#include "learner/ddpgfd/agent.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/common/error.h"
#include "core/policy/observation_normaliser.h"
#include "learner/ddpgfd/targets.h"

namespace apprentice::learner::ddpgfd {
namespace {

nets::CriticSpec CriticSpecFor(const DdpgfdSettings& s, const policy::PolicyConfig& p) {
  nets::CriticSpec c;
  c.obs_dim = p.deterministic.obs_dim;
  c.act_dim = p.deterministic.act_dim;
  c.hidden = s.critic_hidden;
  c.activation = s.critic_activation;
  c.output_init_scale = 3e-3f;
  return c;
}

nets::AdamConfig AdamFor(float lr) {
  nets::AdamConfig a;
  a.learning_rate = lr;
  return a;
}

const policy::PolicyConfig& CheckDeterministic(const policy::PolicyConfig& p) {
  if (p.kind != policy::PolicyKind::kDeterministic)
    throw Error(ErrorCode::kConfig, "ddpgfd learner: policy.kind must be deterministic");
  return p;
}

}  // namespace

DdpgfdAgent::DdpgfdAgent(const DdpgfdSettings& settings, const policy::PolicyConfig& policy_config,
                         uint64_t seed)
    : settings_(settings),
      normalise_(CheckDeterministic(policy_config).normalise_observations),
      policy_(policy_config.deterministic, seed),
      target_policy_(policy_),
      critic_(CriticSpecFor(settings, policy_config), seed + 1),
      target_critic_(critic_),
      critic2_(settings.td3.twin_critics
                   ? nets::QCritic(CriticSpecFor(settings, policy_config), seed + 2)
                   : critic_),
      target_critic2_(critic2_),
      actor_opt_(policy_.parameters().layout(), AdamFor(settings.actor_lr)),
      critic_opt_(critic_.parameters().layout(), AdamFor(settings.critic_lr)),
      critic2_opt_(critic2_.parameters().layout(), AdamFor(settings.critic_lr)),
      normaliser_(
          policy::MakeObservationNormaliser(policy_config, policy_config.deterministic.obs_dim)),
      rng_(seed * 7919 + 17) {
  if (settings.td3.twin_critics && settings.parallel_critics)
    side_ = std::make_unique<SideThread>();
}

bool DdpgfdAgent::CriticStep(nets::QCritic& critic, nets::Adam& opt, const nets::MatrixRef& obs0,
                             bool with_n, bool record, nets::RowVector& dq) {
  const int64_t B = obs0.cols();
  const float lambda_n = with_n ? settings_.lambda_n : 0.0f;
  critic.parameters().ZeroGrad();
  const nets::ConstRowVectorMap q = critic.Forward(obs0, act0_);
  dq.resize(B);
  double loss1 = 0, lossn = 0, abs_td = 0, q_sum = 0;
  if (record) delta_sq_.resize(B);
  for (int64_t b = 0; b < B; ++b) {
    const float w = settings_.use_importance_weights ? current_weights_[b] : 1.0f;
    const float d1 = q[b] - y1_[b];
    const float dn = with_n ? q[b] - yn_[b] : 0.0f;
    loss1 += double{w} * d1 * d1;
    lossn += double{w} * dn * dn;
    dq[b] = 2.0f * w * (d1 + lambda_n * dn) / static_cast<float>(B);
    if (record) {
      delta_sq_[b] = d1 * d1 + lambda_n * dn * dn;
      abs_td += std::abs(d1);
      q_sum += q[b];
    }
  }
  loss1 /= static_cast<double>(B);
  lossn /= static_cast<double>(B);
  if (record) {
    q_data_ = q;
    report_.critic_loss_1 = loss1;
    report_.critic_loss_n = lossn;
    report_.mean_abs_td = abs_td / static_cast<double>(B);
    report_.mean_q = q_sum / static_cast<double>(B);
  }
  if (!std::isfinite(loss1) || !std::isfinite(lossn)) return false;
  critic.Backward(dq, nets::GradMode::kParams);
  double l2 = 0;
  if (settings_.critic_l2 > 0)
    l2 = nets::AddL2Regularisation(critic.parameters(), settings_.critic_l2);
  const float norm = settings_.grad_clip > 0
                         ? nets::ClipGradNorm(critic.parameters(), settings_.grad_clip)
                         : critic.parameters().grads().norm();
  opt.Step(critic.parameters());
  if (record) {
    report_.l2_loss = l2;
    report_.critic_loss = loss1 + lambda_n * lossn + l2;
    report_.critic_grad_norm = norm;
  }
  return true;
}

const UpdateReport& DdpgfdAgent::Update(const replay::SampleBatch& batch, UpdateMode mode) {
  const uint32_t B = batch.batch_size;
  const uint32_t n = batch.sequence_length - 1;
  if (B == 0 || batch.obs_dim != static_cast<uint32_t>(policy_.obs_dim()) ||
      batch.act_dim != static_cast<uint32_t>(policy_.act_dim()))
    throw Error(ErrorCode::kInvalidArgument,
                "ddpgfd agent: batch dimensions do not match the networks");
  const bool with_n = settings_.n_step > 1 && settings_.lambda_n > 0 && n > 1;
  report_ = UpdateReport{};
  const bool twin = settings_.td3.twin_critics;

  GatherInputs(batch, with_n, obs0_raw_, act0_, next_raw_);
  if (normalise_) {
    normaliser_.Update(obs0_raw_);
    normaliser_.Normalise(obs0_raw_, obs0_norm_);
    normaliser_.Normalise(next_raw_, next_norm_);
  }
  const nets::Matrix& obs0 = normalise_ ? obs0_norm_ : obs0_raw_;
  const nets::Matrix& next = normalise_ ? next_norm_ : next_raw_;
  current_weights_ = nets::ConstRowVectorMap(batch.importance_weights.data(), B);

  // 1. Targets.
  rewards_.assign(batch.rewards.begin(), batch.rewards.end());
  if (rewriter_) rewriter_(batch, rewards_);
  a_next_ = target_policy_.Forward(next);
  if (settings_.td3.target_noise > 0)
    SmoothTargetActions(a_next_, policy_.action_low(), policy_.action_high(),
                        settings_.td3.target_noise, settings_.td3.noise_clip, rng_);
  // Critic 2's share runs on the side thread where there is one; every job is waited for before
  // this function goes on (or leaves by an exception: the guard waits, so what a job writes is
  // declared before the guard).
  bool finite2 = true;
  struct WaitOnExit {
    SideThread* side;
    ~WaitOnExit() {
      if (side == nullptr) return;
      try {
        side->Wait();
      } catch (...) {  // the first error is already on its way
      }
    }
  } wait_on_exit{side_.get()};
  if (side_) side_->Start([&] { q2_ = target_critic2_.Forward(next, a_next_); });
  q_next_ = target_critic_.Forward(next, a_next_);
  if (twin) {
    if (side_)
      side_->Wait();
    else
      q2_ = target_critic2_.Forward(next, a_next_);
    q_next_ = q_next_.cwiseMin(q2_);
  }
  ComputeTargets(batch, rewards_, settings_.gamma, with_n, q_next_, y1_, yn_);

  // 2. Critic step(s). In parallel, critic 2 steps whenever its own loss is finite; one after the
  // other, not at all when critic 1's is not (an update with a non-finite loss is a fault either
  // way: the learner counts it and warns).
  if (side_)
    side_->Start([&] { finite2 = CriticStep(critic2_, critic2_opt_, obs0, with_n, false, dq2_); });
  const bool finite1 = CriticStep(critic_, critic_opt_, obs0, with_n, true, dq_);
  if (side_) side_->Wait();
  if (!finite1) {
    report_.finite = false;
    priorities_.clear();
    return report_;
  }
  if (twin && !side_) finite2 = CriticStep(critic2_, critic2_opt_, obs0, with_n, false, dq2_);
  if (!finite2) report_.finite = false;

  // 3. Actor pass: Q(s, π(s)) and its action gradient for every sample; for BC also Q(s, a_demo)
  // of the demonstrations, in the same forward pass (the same critic judges both).
  const bool actor_step = mode != UpdateMode::kPretrainCritic &&
                          (updates_ % static_cast<uint64_t>(settings_.td3.policy_delay)) == 0;
  demo_index_.clear();
  for (uint32_t b = 0; b < B; ++b)
    if (batch.is_demo[b]) demo_index_.push_back(b);
  report_.demo_fraction = static_cast<double>(demo_index_.size()) / B;
  const bool bc = actor_step && settings_.bc_weight > 0 && !demo_index_.empty();
  const int64_t D = bc ? static_cast<int64_t>(demo_index_.size()) : 0;
  const nets::Matrix& a_pi = policy_.Forward(obs0);
  obs_cat_.resize(obs0.rows(), B + D);
  act_cat_.resize(act0_.rows(), B + D);
  obs_cat_.leftCols(B) = obs0;
  act_cat_.leftCols(B) = a_pi;
  for (int64_t d = 0; d < D; ++d) {
    obs_cat_.col(B + d) = obs0.col(demo_index_[d]);
    act_cat_.col(B + d) = act0_.col(demo_index_[d]);
  }
  const nets::ConstRowVectorMap q_all = critic_.Forward(obs_cat_, act_cat_);
  const double mean_q_pi = q_all.leftCols(B).mean();
  {
    double q_demo = 0, q_agent = 0, q_pi_agent = 0;
    for (uint32_t b = 0; b < B; ++b) {
      if (batch.is_demo[b]) {
        q_demo += q_data_[b];
      } else {
        q_agent += q_data_[b];
        q_pi_agent += q_all[b];
      }
    }
    const auto demos = static_cast<double>(demo_index_.size());
    const double agent = static_cast<double>(B) - demos;
    report_.has_demo = demos > 0;
    report_.has_agent = agent > 0;
    report_.mean_q_demo = demos > 0 ? q_demo / demos : 0.0;
    report_.mean_q_agent = agent > 0 ? q_agent / agent : 0.0;
    report_.mean_q_pi_agent = agent > 0 ? q_pi_agent / agent : 0.0;
  }
  nets::RowVector q_demo_full, q_pi_full;
  if (bc) {
    // Q-filter over the whole batch: non-demo entries are ignored by QFilterMask. With twin
    // critics and bc.q_filter_twin_min, both sides are judged by min(Q1, Q2): the actor's own
    // action is where one critic's error is most optimistic.
    q_demo_full = nets::RowVector::Zero(B);
    q_pi_full = q_all.leftCols(B);
    for (int64_t d = 0; d < D; ++d) q_demo_full[demo_index_[d]] = q_all[B + d];
    if (twin && settings_.q_filter && settings_.q_filter_twin_min) {
      const nets::ConstRowVectorMap q2_all = critic2_.Forward(obs_cat_, act_cat_);
      q_pi_full = q_pi_full.cwiseMin(q2_all.leftCols(B));
      for (int64_t d = 0; d < D; ++d) {
        float& q = q_demo_full[demo_index_[d]];
        q = std::min(q, q2_all[B + d]);
      }
    }
  }
  dq_actor_ = nets::RowVector::Zero(B + D);
  dq_actor_.leftCols(B).setOnes();
  const nets::Matrix& grad_all = critic_.Backward(dq_actor_, nets::GradMode::kInputOnly);
  ComputePriorities(delta_sq_, grad_all.leftCols(B), settings_.lambda_grad,
                    settings_.priority_epsilon, priorities_);
  double p_sum = 0;
  for (float p : priorities_) p_sum += p;
  report_.priority_mean = p_sum / B;

  if (actor_step) {
    policy_.parameters().ZeroGrad();
    d_act_ = grad_all.leftCols(B) * (-1.0f / static_cast<float>(B));
    double bc_loss = 0;
    if (bc) {
      const int kept =
          QFilterMask(batch.is_demo, q_demo_full, q_pi_full, settings_.q_filter, mask_);
      report_.q_filter_kept = static_cast<double>(kept) / static_cast<double>(D);
      const float scale = settings_.bc_weight / static_cast<float>(D);
      for (int64_t d = 0; d < D; ++d) {
        const uint32_t b = demo_index_[d];
        if (!mask_[b]) continue;
        const auto diff = (a_pi.col(b) - act0_.col(b)).eval();
        bc_loss += scale * diff.squaredNorm();
        d_act_.col(b) += 2.0f * scale * diff;
      }
    }
    policy_.Backward(d_act_);
    if (settings_.actor_l2 > 0) nets::AddL2Regularisation(policy_.parameters(), settings_.actor_l2);
    report_.actor_grad_norm = settings_.grad_clip > 0
                                  ? nets::ClipGradNorm(policy_.parameters(), settings_.grad_clip)
                                  : policy_.parameters().grads().norm();
    actor_opt_.Step(policy_.parameters());
    report_.actor_loss = -mean_q_pi + bc_loss;
    report_.bc_loss = bc_loss;
    report_.actor_updated = true;
    ++actor_updates_;
  }
  // 4. Targets follow on actor steps (every policy_delay updates, also in critic pretraining).
  if ((updates_ % static_cast<uint64_t>(settings_.td3.policy_delay)) == 0) {
    nets::PolyakUpdate(policy_.parameters(), target_policy_.parameters(), settings_.tau);
    nets::PolyakUpdate(critic_.parameters(), target_critic_.parameters(), settings_.tau);
    if (twin)
      nets::PolyakUpdate(critic2_.parameters(), target_critic2_.parameters(), settings_.tau);
  }
  ++updates_;
  return report_;
}

void DdpgfdAgent::Save(CheckpointWriter& w) const {
  w.PutWeights("agent.policy", policy_.parameters());
  w.PutWeights("agent.target_policy", target_policy_.parameters());
  w.PutWeights("agent.critic", critic_.parameters());
  w.PutWeights("agent.target_critic", target_critic_.parameters());
  w.PutOptimiser("agent.actor_opt", actor_opt_.SaveState());
  w.PutOptimiser("agent.critic_opt", critic_opt_.SaveState());
  w.PutU64("agent.twin", settings_.td3.twin_critics ? 1 : 0);
  if (settings_.td3.twin_critics) {
    w.PutWeights("agent.critic2", critic2_.parameters());
    w.PutWeights("agent.target_critic2", target_critic2_.parameters());
    w.PutOptimiser("agent.critic2_opt", critic2_opt_.SaveState());
  }
  w.PutNormaliser("agent.normaliser", normaliser_.state());
  w.PutU64("agent.updates", updates_);
  w.PutU64("agent.actor_updates", actor_updates_);
  std::ostringstream rng;
  rng << rng_;
  w.PutString("agent.rng", rng.str());
}

void DdpgfdAgent::Load(const CheckpointReader& r) {
  if ((r.GetU64("agent.twin") != 0) != settings_.td3.twin_critics)
    throw Error(ErrorCode::kLayoutMismatch,
                r.path() + ": checkpoint and config disagree on td3.twin_critics");
  r.GetWeights("agent.policy", policy_.parameters());
  r.GetWeights("agent.target_policy", target_policy_.parameters());
  r.GetWeights("agent.critic", critic_.parameters());
  r.GetWeights("agent.target_critic", target_critic_.parameters());
  actor_opt_.LoadState(r.GetOptimiser("agent.actor_opt"));
  critic_opt_.LoadState(r.GetOptimiser("agent.critic_opt"));
  if (settings_.td3.twin_critics) {
    r.GetWeights("agent.critic2", critic2_.parameters());
    r.GetWeights("agent.target_critic2", target_critic2_.parameters());
    critic2_opt_.LoadState(r.GetOptimiser("agent.critic2_opt"));
  }
  const nets::NormaliserState ns = r.GetNormaliser("agent.normaliser");
  if (ns.count > 0) normaliser_.SetState(ns);
  updates_ = r.GetU64("agent.updates");
  actor_updates_ = r.GetU64("agent.actor_updates");
  std::istringstream rng(r.GetString("agent.rng"));
  rng >> rng_;
}

}  // namespace apprentice::learner::ddpgfd
