#include "learner/pofd/agent.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/common/checksummed_file.h"
#include "core/common/error.h"
#include "core/nets/conjugate_gradient.h"
#include "core/nets/losses.h"
#include "core/nets/serialisation.h"
#include "core/nets/state_payload.h"
#include "core/policy/observation_normaliser.h"

namespace apprentice::learner::pofd {
namespace {

nets::CriticSpec ValueSpec(const OnPolicySettings& s, int obs_dim) {
  nets::CriticSpec spec;
  spec.obs_dim = obs_dim;
  spec.hidden = s.value.hidden;
  spec.activation = s.value.activation;
  return spec;
}

const nets::GaussianPolicySpec& GaussianSpec(const policy::PolicyConfig& c) {
  if (c.kind != policy::PolicyKind::kGaussian)
    throw Error(ErrorCode::kConfig,
                "field 'policy.kind': the on-policy learners train a gaussian policy");
  return c.gaussian;
}

bool AllFinite(const nets::Parameters& p) { return p.values().allFinite(); }

}  // namespace

OnPolicyAgent::OnPolicyAgent(const OnPolicySettings& settings,
                             const policy::PolicyConfig& policy_config, uint64_t seed)
    : settings_(settings),
      policy_config_(policy_config),
      normalise_(policy_config.normalise_observations),
      policy_(GaussianSpec(policy_config), seed),
      value_(ValueSpec(settings, policy_config.gaussian.obs_dim), seed + 1),
      normaliser_(policy::MakeObservationNormaliser(policy_config, policy_config.gaussian.obs_dim)),
      policy_adam_(
          policy_.parameters().layout(),
          nets::AdamConfig{settings.optimiser == Optimiser::kBc ? settings.bc.learning_rate
                                                                : settings.ppo.learning_rate,
                           0.9f, 0.999f, 1e-5f, 0.0f}),
      value_adam_(value_.parameters().layout(),
                  nets::AdamConfig{settings.value.learning_rate, 0.9f, 0.999f, 1e-5f, 0.0f}),
      rng_(seed * 6364136223846793005ULL + 1442695040888963407ULL) {}

void OnPolicyAgent::Normalise(const nets::MatrixRef& obs, nets::Matrix& out) const {
  if (normalise_) {
    normaliser_.Normalise(obs, out);
  } else {
    out = obs;
  }
}

void OnPolicyAgent::Values(const RolloutBatch& batch, std::vector<float>& values,
                           std::vector<float>& bootstrap_values) {
  nets::Matrix tmp;
  Normalise(batch.obs(), tmp);
  auto v = value_.Forward(tmp);
  values.assign(v.data(), v.data() + v.cols());
  bootstrap_values.clear();
  if (batch.bootstrap_obs().cols() > 0) {
    Normalise(batch.bootstrap_obs(), tmp);
    auto b = value_.Forward(tmp);
    bootstrap_values.assign(b.data(), b.data() + b.cols());
  }
}

void OnPolicyAgent::ObserveBatch(const RolloutBatch& batch) {
  if (normalise_ && batch.size() > 0) normaliser_.Update(batch.obs());
}

void OnPolicyAgent::Gather(const std::vector<int>& idx, size_t begin, size_t end) {
  const auto b = static_cast<Eigen::Index>(end - begin);
  mb_obs_.resize(obs_n_.rows(), b);
  mb_act_.resize(act_.rows(), b);
  mb_old_.resize(b);
  for (Eigen::Index j = 0; j < b; ++j) {
    const int i = idx[begin + static_cast<size_t>(j)];
    mb_obs_.col(j) = obs_n_.col(i);
    mb_act_.col(j) = act_.col(i);
    mb_old_(j) = old_logp_(i);
  }
}

UpdateReport OnPolicyAgent::Update(const RolloutBatch& batch) {
  UpdateReport report;
  const size_t n = batch.size();
  if (n == 0) throw Error(ErrorCode::kInvalidArgument, "OnPolicyAgent::Update: empty batch");
  std::vector<float> values, boot, advantages, returns;
  Values(batch, values, boot);
  ComputeGae(batch, batch.training_rewards(), values, boot, settings_.gamma, settings_.gae_lambda,
             advantages, returns);
  double mean = 0, sq = 0, ret = 0;
  for (size_t i = 0; i < n; ++i) {
    mean += advantages[i];
    ret += returns[i];
  }
  mean /= static_cast<double>(n);
  for (size_t i = 0; i < n; ++i) sq += (advantages[i] - mean) * (advantages[i] - mean);
  const double stddev = std::sqrt(sq / static_cast<double>(n));
  report.mean_advantage = mean;
  report.advantage_std = stddev;
  report.mean_return = ret / static_cast<double>(n);
  {  // explained variance of V for the λ-returns, before fitting
    double rm = report.mean_return, var_r = 0, var_e = 0;
    for (size_t i = 0; i < n; ++i) {
      var_r += (returns[i] - rm) * (returns[i] - rm);
      var_e += (returns[i] - values[i]) * (returns[i] - values[i]);
    }
    report.explained_variance = var_r > 0 ? 1.0 - var_e / var_r : 0.0;
  }
  if (settings_.normalise_advantages)
    for (auto& a : advantages) a = static_cast<float>((a - mean) / (stddev + 1e-8));

  Normalise(batch.obs(), obs_n_);
  act_ = batch.actions();
  old_logp_ =
      Eigen::Map<const nets::RowVector>(batch.log_probs().data(), static_cast<Eigen::Index>(n));
  if (settings_.optimiser == Optimiser::kTrpo) {
    TrpoStep(advantages, report);
  } else {
    PpoStep(advantages, report);
  }
  FitValue(returns, report);
  report.finite = AllFinite(policy_.parameters()) && AllFinite(value_.parameters()) &&
                  std::isfinite(report.policy_loss) && std::isfinite(report.value_loss);
  ++updates_;
  return report;
}

void OnPolicyAgent::PpoStep(const std::vector<float>& advantages, UpdateReport& report) {
  const size_t n = advantages.size();
  const size_t mb = std::min<size_t>(static_cast<size_t>(settings_.ppo.minibatch), n);
  std::vector<int> idx(n);
  std::iota(idx.begin(), idx.end(), 0);
  policy_.Forward(obs_n_);
  policy_.Entropy(ent_);
  report.entropy = ent_.mean();
  nets::Parameters& p = policy_.parameters();
  for (int epoch = 0; epoch < settings_.ppo.epochs; ++epoch) {
    std::shuffle(idx.begin(), idx.end(), rng_);
    double loss = 0, kl = 0, clip = 0, norm = 0;
    int steps = 0;
    for (size_t begin = 0; begin + mb <= n; begin += mb) {
      Gather(idx, begin, begin + mb);
      mb_adv_.resize(static_cast<Eigen::Index>(mb));
      for (size_t j = 0; j < mb; ++j)
        mb_adv_(static_cast<Eigen::Index>(j)) = advantages[idx[begin + j]];
      policy_.Forward(mb_obs_);
      policy_.LogProb(mb_act_, logp_);
      const nets::PpoLossStats s =
          nets::PpoClipLoss(logp_, mb_old_, mb_adv_, settings_.ppo.clip, d_logp_);
      d_ent_.setConstant(static_cast<Eigen::Index>(mb),
                         -settings_.lambda2 / static_cast<float>(mb));
      p.ZeroGrad();
      policy_.Backward(mb_act_, d_logp_, d_ent_);
      norm +=
          settings_.grad_clip > 0 ? nets::ClipGradNorm(p, settings_.grad_clip) : p.grads().norm();
      policy_adam_.Step(p);
      loss += s.loss;
      kl += s.approx_kl;
      clip += s.clip_fraction;
      ++steps;
    }
    if (steps > 0) {
      report.policy_loss = loss / steps;
      report.approx_kl = kl / steps;
      report.clip_fraction = clip / steps;
      report.grad_norm = norm / steps;
    }
    report.epochs = epoch + 1;
    if (settings_.ppo.target_kl > 0 && report.approx_kl > 1.5 * settings_.ppo.target_kl) break;
  }
}

void OnPolicyAgent::TrpoStep(const std::vector<float>& advantages, UpdateReport& report) {
  const auto n = static_cast<Eigen::Index>(advantages.size());
  const TrpoSettings& t = settings_.trpo;
  const float lambda2 = settings_.lambda2;
  nets::Parameters& p = policy_.parameters();
  const Eigen::Map<const nets::RowVector> adv(advantages.data(), n);

  // Surrogate L(θ) = mean(exp(logp − logp_b)·A) + λ2·mean(H) at the last Forward.
  auto surrogate = [&](nets::RowVector* ratio_out) {
    policy_.LogProb(act_, logp_);
    policy_.Entropy(ent_);
    const nets::RowVector ratio = (logp_ - old_logp_).array().exp().matrix();
    if (ratio_out != nullptr) *ratio_out = ratio;
    return static_cast<double>(ratio.cwiseProduct(adv).mean()) +
           lambda2 * static_cast<double>(ent_.mean());
  };
  policy_.Forward(obs_n_);
  const nets::Matrix mean_old = policy_.mean(), log_std_old = policy_.log_std();
  nets::RowVector ratio;
  const double l_old = surrogate(&ratio);
  report.entropy = ent_.mean();
  d_logp_ = -(ratio.cwiseProduct(adv)) / static_cast<float>(n);
  d_ent_.setConstant(n, -lambda2 / static_cast<float>(n));
  p.ZeroGrad();
  policy_.Backward(act_, d_logp_, d_ent_);
  const nets::Vector g = -p.grads();  // ∇θ L
  report.grad_norm = g.norm();
  report.policy_loss = -l_old;
  report.step_accepted = false;
  if (!(g.norm() > 0) || !g.allFinite()) return;

  // The Forward above is at θ_old over the whole batch: F is the Fisher matrix there.
  nets::Vector fx;
  const nets::LinearOperator fisher = [&](const nets::Vector& v, nets::Vector& out) {
    policy_.FisherVectorProduct(v, t.cg_damping, out);
  };
  const nets::Vector x = nets::ConjugateGradient(fisher, g, t.cg_iters);
  fisher(x, fx);
  const double xfx = x.dot(fx);
  if (!(xfx > 0) || !std::isfinite(xfx)) return;
  const nets::Vector step = x * static_cast<float>(std::sqrt(2.0 * t.max_kl / xfx));
  const double expected = g.dot(step);
  report.expected_improvement = expected;
  const nets::Vector theta_old = p.values();
  nets::RowVector kl;
  double frac = 1.0;
  for (int k = 0; k < t.backtrack_iters; ++k) {
    const nets::Vector theta = theta_old + static_cast<float>(frac) * step;
    p.SetValues(std::span<const float>(theta.data(), static_cast<size_t>(theta.size())));
    policy_.Forward(obs_n_);
    const double l_new = surrogate(nullptr);
    nets::DiagGaussianKl(mean_old, log_std_old, policy_.mean(), policy_.log_std(), kl);
    const double mean_kl = kl.mean();
    const double improvement = l_new - l_old;
    report.line_search_steps = k + 1;
    if (std::isfinite(l_new) && std::isfinite(mean_kl) && mean_kl <= t.max_kl && improvement > 0 &&
        improvement >= t.accept_ratio * expected * frac) {
      report.step_accepted = true;
      report.kl = mean_kl;
      report.improvement = improvement;
      report.policy_loss = -l_new;
      return;
    }
    frac *= t.backtrack_ratio;
  }
  p.SetValues(std::span<const float>(theta_old.data(), static_cast<size_t>(theta_old.size())));
}

void OnPolicyAgent::FitValue(const std::vector<float>& returns, UpdateReport& report) {
  const size_t n = returns.size();
  const size_t mb = std::min<size_t>(static_cast<size_t>(settings_.value.minibatch), n);
  std::vector<int> idx(n);
  std::iota(idx.begin(), idx.end(), 0);
  nets::Parameters& p = value_.parameters();
  for (int epoch = 0; epoch < settings_.value.epochs; ++epoch) {
    std::shuffle(idx.begin(), idx.end(), rng_);
    double loss = 0;
    int steps = 0;
    for (size_t begin = 0; begin + mb <= n; begin += mb) {
      mb_obs_.resize(obs_n_.rows(), static_cast<Eigen::Index>(mb));
      mb_ret_.resize(static_cast<Eigen::Index>(mb));
      for (size_t j = 0; j < mb; ++j) {
        mb_obs_.col(static_cast<Eigen::Index>(j)) = obs_n_.col(idx[begin + j]);
        mb_ret_(static_cast<Eigen::Index>(j)) = returns[idx[begin + j]];
      }
      const nets::RowVector v = value_.Forward(mb_obs_);
      loss += nets::MseLoss(v, mb_ret_, d_v_);
      p.ZeroGrad();
      value_.Backward(d_v_);
      if (settings_.grad_clip > 0) nets::ClipGradNorm(p, settings_.grad_clip);
      value_adam_.Step(p);
      ++steps;
    }
    if (steps > 0) report.value_loss = loss / steps;
  }
}

void OnPolicyAgent::SetDemonstrations(const demos::DemoDataset& demos) {
  const int n = policy_.obs_dim(), m = policy_.act_dim();
  if (demos.obs_dim != n || demos.act_dim != m || demos.size() == 0)
    throw Error(ErrorCode::kDataFile,
                "bc: demonstrations of dims " + std::to_string(demos.obs_dim) + "/" +
                    std::to_string(demos.act_dim) + " (" + std::to_string(demos.size()) +
                    " rows) for a policy of " + std::to_string(n) + "/" + std::to_string(m));
  const auto rows = static_cast<Eigen::Index>(demos.size());
  const nets::ConstMatrixMap obs(demos.observations.data(), n, rows);
  if (normalise_) {
    normaliser_ = policy::MakeObservationNormaliser(policy_config_, n);
    normaliser_.Update(obs);
  }
  Normalise(obs, demo_obs_n_);
  demo_act_ = nets::ConstMatrixMap(demos.actions.data(), m, rows);
}

UpdateReport OnPolicyAgent::BcUpdate(int updates) {
  UpdateReport report;
  if (demo_act_.cols() == 0)
    throw Error(ErrorCode::kInvalidArgument, "BcUpdate: no demonstrations");
  const auto rows = static_cast<size_t>(demo_act_.cols());
  const size_t mb = std::min<size_t>(static_cast<size_t>(settings_.bc.minibatch), rows);
  std::uniform_int_distribution<size_t> pick(0, rows - 1);
  nets::Parameters& p = policy_.parameters();
  double loss = 0, norm = 0;
  for (int u = 0; u < updates; ++u) {
    mb_obs_.resize(demo_obs_n_.rows(), static_cast<Eigen::Index>(mb));
    mb_act_.resize(demo_act_.rows(), static_cast<Eigen::Index>(mb));
    for (size_t j = 0; j < mb; ++j) {
      const auto i = static_cast<Eigen::Index>(pick(rng_));
      mb_obs_.col(static_cast<Eigen::Index>(j)) = demo_obs_n_.col(i);
      mb_act_.col(static_cast<Eigen::Index>(j)) = demo_act_.col(i);
    }
    policy_.Forward(mb_obs_);
    policy_.LogProb(mb_act_, logp_);
    loss += -static_cast<double>(logp_.mean());
    d_logp_.setConstant(static_cast<Eigen::Index>(mb), -1.0f / static_cast<float>(mb));
    d_ent_.setZero(static_cast<Eigen::Index>(mb));
    p.ZeroGrad();
    policy_.Backward(mb_act_, d_logp_, d_ent_);
    norm += settings_.grad_clip > 0 ? nets::ClipGradNorm(p, settings_.grad_clip) : p.grads().norm();
    policy_adam_.Step(p);
  }
  report.policy_loss = loss / std::max(updates, 1);
  report.grad_norm = norm / std::max(updates, 1);
  report.epochs = updates;
  report.finite = AllFinite(p) && std::isfinite(report.policy_loss);
  ++updates_;
  return report;
}

void OnPolicyAgent::Save(CheckpointWriter& w) const {
  w.PutU64("agent.updates", updates_);
  w.PutWeights("agent.policy", policy_.parameters());
  w.PutWeights("agent.value", value_.parameters());
  w.PutOptimiser("agent.policy_opt", policy_adam_.SaveState());
  w.PutOptimiser("agent.value_opt", value_adam_.SaveState());
  w.PutNormaliser("agent.normaliser", normaliser_.state());
}

void OnPolicyAgent::Load(const CheckpointReader& r) {
  const uint64_t updates = r.GetU64("agent.updates");
  const nets::OptimiserState po = r.GetOptimiser("agent.policy_opt");
  const nets::OptimiserState vo = r.GetOptimiser("agent.value_opt");
  const nets::NormaliserState ns = r.GetNormaliser("agent.normaliser");
  r.GetWeights("agent.policy", policy_.parameters());
  r.GetWeights("agent.value", value_.parameters());
  policy_adam_.LoadState(po);
  value_adam_.LoadState(vo);
  if (ns.count > 0) normaliser_.SetState(ns);
  updates_ = updates;
}

}  // namespace apprentice::learner::pofd
