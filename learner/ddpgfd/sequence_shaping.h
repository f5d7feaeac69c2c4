// POfD reward shaping of sampled n-step sequences for the off-policy learners (ddpgfd, ddpg, td3):
// the rewards of every stored step of a batch, demonstrations included, are rewritten with the
// discriminator before the 1-step and n-step targets are computed:
//   r'_bk = w_env · r_bk + λ1 · (−log D_w(s_bk, a_bk)),   k < lengths[b]
// with core/shaping's formula (ShapeRewards, −log D_w = softplus of the expert logit) and its
// DiscriminatorModel (the same input preparation and normaliser as the discriminator server).
// Padding past lengths[b] is left as it is (no target reads it). Not thread-safe.
#pragma once

#include <cstdint>
#include <vector>

#include "core/nets/tensor.h"
#include "core/replay/sample_batch.h"
#include "core/shaping/discriminator_model.h"
#include "core/shaping/reward_shaping.h"

namespace apprentice::learner::ddpgfd {

struct SequenceShapingReport {
  uint64_t steps = 0;     // steps rewritten (Σ lengths)
  double mean_bonus = 0;  // mean −log D_w over them
  double mean_term = 0;   // mean λ1 · (−log D_w): what shaping added per step
};

class SequenceShaper {
 public:
  // model: the discriminator the rewards are shaped with (kept by the caller, outlives this).
  explicit SequenceShaper(shaping::DiscriminatorModel& model) : model_(model) {}

  // rewards: B × (L−1) row-major, as batch.rewards (the agent passes a copy of them). Throws
  // Error(kInvalidArgument) when sizes or dimensions do not fit the batch or the model.
  const SequenceShapingReport& Shape(const replay::SampleBatch& batch,
                                     const shaping::ShapingTerms& terms,
                                     std::vector<float>& rewards);
  const SequenceShapingReport& report() const { return report_; }

 private:
  shaping::DiscriminatorModel& model_;
  SequenceShapingReport report_;
  nets::Matrix obs_, act_;
  std::vector<float> gathered_, logits_;
};

// Without discriminator weights: r' = w_env · r for the stored steps (λ1 term absent).
void WeightEnvRewards(const replay::SampleBatch& batch, float env_weight,
                      std::vector<float>& rewards);

}  // namespace apprentice::learner::ddpgfd
