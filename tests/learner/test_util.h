// Helpers of the learner tests: small settings, policy configs and random sample batches.
#pragma once

#include <random>

#include "core/policy/policy_config.h"
#include "core/replay/sample_batch.h"
#include "learner/ddpgfd/settings.h"
#include "proto/trajectory.h"

namespace apprentice::learner::testing {

inline policy::PolicyConfig SmallPolicy(int od, int ad, std::vector<int> hidden = {16, 16}) {
  policy::PolicyConfig p;
  p.kind = policy::PolicyKind::kDeterministic;
  p.deterministic.obs_dim = od;
  p.deterministic.act_dim = ad;
  p.deterministic.hidden = std::move(hidden);
  p.deterministic.action_low.assign(ad, -2.0f);
  p.deterministic.action_high.assign(ad, 2.0f);
  p.deterministic.output_init_scale = 0.5f;
  return p;
}

inline ddpgfd::DdpgfdSettings SmallSettings() {
  ddpgfd::DdpgfdSettings s;
  s.batch_size = 16;
  s.n_step = 3;
  s.gamma = 0.9f;
  s.lambda_n = 0.7f;
  s.critic_l2 = 1e-4f;
  s.lambda_grad = 0.5f;
  s.priority_epsilon = 1e-3f;
  s.critic_hidden = {16, 16};
  s.tau = 0.05f;
  return s;
}

// A batch of b random sequences of up to seq_len − 1 transitions; some end terminated, some
// truncated, every third is a demonstration.
inline replay::SampleBatch RandomBatch(uint32_t b, uint32_t seq_len, uint32_t od, uint32_t ad,
                                       uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<float> normal(0.0f, 1.0f);
  std::uniform_real_distribution<float> uniform(0.0f, 1.0f);
  replay::SampleBatch batch;
  batch.Resize(b, seq_len, od, ad, false);
  const uint32_t n = seq_len - 1;
  for (uint32_t i = 0; i < b; ++i) {
    const uint32_t m = 1 + static_cast<uint32_t>(rng() % n);
    batch.lengths[i] = m;
    batch.keys[i] = 1000 + i;
    batch.importance_weights[i] = 0.25f + 0.75f * uniform(rng);
    batch.probabilities[i] = 1.0f / b;
    batch.is_demo[i] = i % 3 == 0 ? 1 : 0;
    for (uint32_t k = 0; k <= m; ++k)
      for (uint32_t d = 0; d < od; ++d)
        batch.observations[(size_t{i} * seq_len + k) * od + d] = normal(rng);
    for (uint32_t k = 0; k < m; ++k) {
      for (uint32_t d = 0; d < ad; ++d)
        batch.actions[(size_t{i} * n + k) * ad + d] = std::clamp(normal(rng), -2.0f, 2.0f);
      batch.rewards[size_t{i} * n + k] = normal(rng);
    }
    if (i % 4 == 1) batch.step_flags[size_t{i} * n + m - 1] = apprentice_msg_kStepTerminated;
    if (i % 4 == 2) batch.step_flags[size_t{i} * n + m - 1] = apprentice_msg_kStepTruncated;
  }
  return batch;
}

}  // namespace apprentice::learner::testing
