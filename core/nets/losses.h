// Losses of the learners with their gradients. Batches are row vectors (1 x B), one value per
// sample; each function writes dL/dinput into preallocated outputs (resized, so a fixed batch size
// never allocates) and returns the loss, accumulated in double.
#pragma once

#include "core/nets/tensor.h"

namespace apprentice::nets {

// log(1 + exp(x)) without overflow: max(x, 0) + log1p(exp(-|x|)).
float Softplus(float x);
void Softplus(const RowVectorRef& x, RowVector& out);
// log(sigmoid(x)) = -softplus(-x): POfD's log D(s, a) from a logit, finite for any finite x.
void LogSigmoid(const RowVectorRef& x, RowVector& out);
float Sigmoid(float x);  // 1/(1 + exp(-x)), never overflows

// mean_i w_i (pred_i - target_i)^2 * scale (w = 1 without weights). d_pred = dL/dpred.
// The critic loss (with importance weights for prioritised replay) and the value loss.
double MseLoss(const RowVectorRef& pred, const RowVectorRef& target, RowVector& d_pred,
               float scale = 1.0f);
double WeightedMseLoss(const RowVectorRef& pred, const RowVectorRef& target,
                       const RowVectorRef& weights, RowVector& d_pred, float scale = 1.0f);

struct PpoLossStats {
  double loss = 0;           // mean over the batch of max(-A r, -A clip(r, 1-eps, 1+eps))
  double approx_kl = 0;      // mean((r - 1) - log r), a non-negative KL estimate
  double clip_fraction = 0;  // share of samples with |r - 1| > eps
};
// PPO's clipped surrogate; r = exp(logp - old_logp). d_logp = dL/dlogp.
PpoLossStats PpoClipLoss(const RowVectorRef& logp, const RowVectorRef& old_logp,
                         const RowVectorRef& advantages, float clip, RowVector& d_logp);

// Discriminator loss in logit space, expert (demonstration) label 1, agent label 0:
//   L = mean_expert softplus(-l) + mean_agent softplus(l)
// = -mean log D(expert) - mean log(1 - D(agent)). Finite for any finite logits.
double DiscriminatorLoss(const RowVectorRef& expert_logits, const RowVectorRef& agent_logits,
                         RowVector& d_expert, RowVector& d_agent);

// KL(old || new) between diagonal Gaussians, per sample (1 x B), summed over dimensions:
//   sum_i log(s_new/s_old) + (s_old^2 + (m_old - m_new)^2) / (2 s_new^2) - 1/2.
// Inputs are act_dim x B. When d_mean_new/d_log_std_new are given they receive the gradient of
// scale * sum_b kl_b with respect to the new mean and log_std (pass scale = 1/B for a mean).
void DiagGaussianKl(const MatrixRef& mean_old, const MatrixRef& log_std_old,
                    const MatrixRef& mean_new, const MatrixRef& log_std_new, RowVector& kl,
                    Matrix* d_mean_new = nullptr, Matrix* d_log_std_new = nullptr,
                    float scale = 1.0f);

}  // namespace apprentice::nets
