#include "learner/ddpgfd/sequence_shaping.h"

#include <algorithm>
#include <span>

#include "core/common/error.h"

namespace apprentice::learner::ddpgfd {
namespace {

void CheckSizes(const replay::SampleBatch& batch, const std::vector<float>& rewards) {
  const uint32_t n = batch.sequence_length - 1;
  if (batch.sequence_length < 2 || rewards.size() != size_t{batch.batch_size} * n ||
      batch.lengths.size() != batch.batch_size)
    throw Error(ErrorCode::kInvalidArgument, "reward shaping: rewards do not match the batch");
  for (uint32_t m : batch.lengths)
    if (m == 0 || m > n) throw Error(ErrorCode::kInvalidArgument, "reward shaping: sequence length out of range");
}

}  // namespace

const SequenceShapingReport& SequenceShaper::Shape(const replay::SampleBatch& batch,
                                                   const shaping::ShapingTerms& terms,
                                                   std::vector<float>& rewards) {
  CheckSizes(batch, rewards);
  const uint32_t B = batch.batch_size, L = batch.sequence_length, n = L - 1;
  const uint32_t od = batch.obs_dim, ad = batch.act_dim;
  if (od != static_cast<uint32_t>(model_.obs_dim()) || ad != static_cast<uint32_t>(model_.act_dim()))
    throw Error(ErrorCode::kInvalidArgument, "reward shaping: batch dimensions do not match the discriminator");
  uint64_t steps = 0;
  for (uint32_t m : batch.lengths) steps += m;
  // Every stored step (s_bk, a_bk) as one column: one forward pass for the whole batch.
  obs_.resize(od, static_cast<Eigen::Index>(steps));
  act_.resize(ad, static_cast<Eigen::Index>(steps));
  gathered_.resize(steps);
  Eigen::Index col = 0;
  for (uint32_t b = 0; b < B; ++b) {
    for (uint32_t k = 0; k < batch.lengths[b]; ++k, ++col) {
      const float* o = batch.observations.data() + (size_t{b} * L + k) * od;
      const float* a = batch.actions.data() + (size_t{b} * n + k) * ad;
      std::copy(o, o + od, obs_.col(col).data());
      std::copy(a, a + ad, act_.col(col).data());
      gathered_[col] = rewards[size_t{b} * n + k];
    }
  }
  const nets::ConstRowVectorMap l = model_.Logits(obs_, act_);
  logits_.assign(l.data(), l.data() + l.cols());
  shaping::ShapeRewards(gathered_, logits_, terms, gathered_);
  double bonus = 0;
  for (float v : logits_) bonus += shaping::NegLogDw(v);
  col = 0;
  for (uint32_t b = 0; b < B; ++b)
    for (uint32_t k = 0; k < batch.lengths[b]; ++k, ++col) rewards[size_t{b} * n + k] = gathered_[col];
  report_.steps = steps;
  report_.mean_bonus = steps > 0 ? bonus / static_cast<double>(steps) : 0.0;
  report_.mean_term = report_.mean_bonus * terms.lambda1;
  return report_;
}

void WeightEnvRewards(const replay::SampleBatch& batch, float env_weight, std::vector<float>& rewards) {
  CheckSizes(batch, rewards);
  if (env_weight == 1.0f) return;
  const uint32_t n = batch.sequence_length - 1;
  for (uint32_t b = 0; b < batch.batch_size; ++b)
    for (uint32_t k = 0; k < batch.lengths[b]; ++k) rewards[size_t{b} * n + k] *= env_weight;
}

}  // namespace apprentice::learner::ddpgfd
