#include "core/discriminator/trainer.h"

#include <algorithm>
#include <cmath>

#include "core/common/checksummed_file.h"
#include "core/common/error.h"
#include "core/nets/losses.h"
#include "core/nets/serialisation.h"
#include "core/nets/state_payload.h"

namespace apprentice::discriminator {

DiscriminatorTrainer::DiscriminatorTrainer(const DiscriminatorSettings& settings,
                                           const envs::EnvSpec& env,
                                           const demos::DemoDataset& expert)
    : settings_(settings),
      model_(settings.spec, env, settings.seed),
      adam_(model_.net().parameters().layout(),
            nets::AdamConfig{settings.learning_rate, 0.9f, 0.999f, 1e-8f, settings.weight_decay}),
      rng_(settings.seed * 7919u + 17u) {
  if (expert.size() == 0)
    throw Error(ErrorCode::kDataFile, "discriminator: the demonstrations hold no transitions");
  if (expert.obs_dim != env.obs_dim || expert.act_dim != env.act_dim)
    throw Error(ErrorCode::kDataFile,
                "discriminator: demonstrations of dims " + std::to_string(expert.obs_dim) + "/" +
                    std::to_string(expert.act_dim) + " for a task of " +
                    std::to_string(env.obs_dim) + "/" + std::to_string(env.act_dim));
  const auto n = static_cast<Eigen::Index>(expert.size());
  model_.PrepareInput(nets::ConstMatrixMap(expert.observations.data(), env.obs_dim, n),
                      nets::ConstMatrixMap(expert.actions.data(), env.act_dim, n), expert_);
  if (settings_.normalise_input) model_.normaliser().Update(expert_);
  window_.resize(model_.input_dim(), std::max(1, settings.window_steps));
  window_rewards_.assign(static_cast<size_t>(window_.cols()), 0.0f);
}

void DiscriminatorTrainer::AddPolicySteps(std::span<const float> obs, std::span<const float> act,
                                          std::span<const float> rewards, int steps) {
  const int n = model_.obs_dim(), m = model_.act_dim();
  if (steps <= 0) return;
  if (obs.size() < size_t(steps) * n || act.size() < size_t(steps) * m ||
      rewards.size() < size_t(steps))
    throw Error(ErrorCode::kInvalidArgument, "DiscriminatorTrainer::AddPolicySteps: short buffers");
  model_.PrepareInput(nets::ConstMatrixMap(obs.data(), n, steps),
                      nets::ConstMatrixMap(act.data(), m, steps), step_in_);
  if (settings_.normalise_input) model_.normaliser().Update(step_in_);
  const size_t cap = static_cast<size_t>(window_.cols());
  for (int t = 0; t < steps; ++t) {
    window_.col(static_cast<Eigen::Index>(window_next_)) = step_in_.col(t);
    window_rewards_[window_next_] = rewards[t];
    window_next_ = (window_next_ + 1) % cap;
    window_filled_ = std::min(cap, window_filled_ + 1);
  }
  added_ += static_cast<uint64_t>(steps);
}

void DiscriminatorTrainer::Sample(const nets::Matrix& from, size_t available, int count,
                                  nets::Matrix& out, int offset) {
  std::uniform_int_distribution<size_t> pick(0, available - 1);
  for (int i = 0; i < count; ++i)
    out.col(offset + i) = from.col(static_cast<Eigen::Index>(pick(rng_)));
}

TrainReport DiscriminatorTrainer::Train(int updates) {
  if (window_filled_ == 0)
    throw Error(ErrorCode::kInvalidArgument, "DiscriminatorTrainer::Train: no policy pairs");
  const int b = settings_.batch_size;
  const float beta = settings_.entropy_weight;
  TrainReport report;
  batch_.resize(model_.input_dim(), 2 * b);
  nets::Parameters& params = model_.net().parameters();
  for (int u = 0; u < updates; ++u) {
    Sample(expert_, static_cast<size_t>(expert_.cols()), b, batch_, 0);
    Sample(window_, window_filled_, b, batch_, b);
    const nets::RowVector logits = model_.LogitsOfPrepared(batch_);
    report.loss +=
        nets::DiscriminatorLoss(logits.leftCols(b), logits.rightCols(b), d_expert_, d_agent_);
    d_logits_.resize(2 * b);
    d_logits_.leftCols(b) = d_expert_;
    d_logits_.rightCols(b) = d_agent_;
    double entropy = 0;
    for (int i = 0; i < 2 * b; ++i) {
      const float l = logits(i), p = nets::Sigmoid(l);
      entropy += p * nets::Softplus(-l) + (1 - p) * nets::Softplus(l);
      // d(−β·mean H)/dl with dH/dl = −l p (1 − p).
      d_logits_(i) += beta * l * p * (1 - p) / static_cast<float>(2 * b);
      if (i < b ? l > 0 : l < 0) (i < b ? report.expert_accuracy : report.policy_accuracy) += 1.0;
    }
    report.entropy += entropy / (2.0 * b);
    params.ZeroGrad();
    model_.net().Backward(d_logits_);
    report.grad_norm += settings_.grad_clip > 0 ? nets::ClipGradNorm(params, settings_.grad_clip)
                                                : params.grads().norm();
    adam_.Step(params);
    ++report.updates;
  }
  updates_ += report.updates;
  if (report.updates > 0) {
    const double u = static_cast<double>(report.updates);
    report.loss /= u;
    report.entropy /= u;
    report.grad_norm /= u;
    report.expert_accuracy /= u * b;
    report.policy_accuracy /= u * b;
  }
  return report;
}

DiscriminatorTrainer::RewardReport DiscriminatorTrainer::Rewards(const shaping::ShapingTerms& terms,
                                                                 int steps) {
  RewardReport r;
  const size_t cap = static_cast<size_t>(window_.cols());
  const size_t n = std::min(window_filled_, static_cast<size_t>(std::max(steps, 0)));
  if (n > 0) {
    batch_.resize(model_.input_dim(), static_cast<Eigen::Index>(n));
    std::vector<float> rewards(n), shaped(n), logits(n);
    for (size_t i = 0; i < n; ++i) {
      const size_t idx = (window_next_ + cap - n + i) % cap;
      batch_.col(static_cast<Eigen::Index>(i)) = window_.col(static_cast<Eigen::Index>(idx));
      rewards[i] = window_rewards_[idx];
    }
    const auto l = model_.LogitsOfPrepared(batch_);
    std::copy(l.data(), l.data() + n, logits.begin());
    shaping::ShapeRewards(rewards, logits, terms, shaped);
    for (size_t i = 0; i < n; ++i) {
      r.mean_shaped_reward += shaped[i];
      r.mean_bonus += shaping::NegLogDw(logits[i]);
    }
    r.mean_shaped_reward /= static_cast<double>(n);
    r.mean_bonus /= static_cast<double>(n);
  }
  const Eigen::Index ne = std::min<Eigen::Index>(expert_.cols(), 1024);
  const auto le = model_.LogitsOfPrepared(expert_.leftCols(ne));
  for (Eigen::Index i = 0; i < ne; ++i) r.mean_expert_bonus += shaping::NegLogDw(le(i));
  r.mean_expert_bonus /= static_cast<double>(ne);
  return r;
}

std::string DiscriminatorTrainer::SaveState() const {
  PayloadWriter w;
  w.Put<uint64_t>(updates_);
  w.Put<uint64_t>(added_);
  nets::PutWeights(w, model_.net().parameters());
  nets::PutOptimiserState(w, adam_.SaveState());
  nets::PutNormaliserState(w, model_.normaliser().state());
  return w.str();
}

void DiscriminatorTrainer::LoadState(std::string_view payload, const std::string& source) {
  PayloadReader r(payload, source);
  const uint64_t updates = r.Get<uint64_t>();
  const uint64_t added = r.Get<uint64_t>();
  const nets::FlatWeights flat = nets::GetWeights(r);
  const nets::OptimiserState opt = nets::GetOptimiserState(r);
  const nets::NormaliserState norm = nets::GetNormaliserState(r);
  if (!r.done())
    throw Error(ErrorCode::kCorrupt, source + ": trailing bytes in the discriminator state");
  nets::ImportWeights(flat, model_.net().parameters());
  adam_.LoadState(opt);
  if (norm.count > 0) {
    if (norm.mean.size() != static_cast<size_t>(model_.input_dim()))
      throw Error(ErrorCode::kLayoutMismatch, source + ": normaliser of another input dimension");
    model_.normaliser().SetState(norm);
  }
  updates_ = updates;
  added_ = added;
}

}  // namespace apprentice::discriminator
