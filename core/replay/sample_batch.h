// A batch of sampled sequences, laid out exactly as apprentice_msg_SampleReply
// (proto/sampling.idl) so the service can hand the arrays to DDS without reshaping:
// observations B × L × obs_dim (row k = observation after k steps), actions B × (L−1) × act_dim,
// rewards/dense_rewards/step_flags B × (L−1); zero padding past lengths[b].
//
// The learner's targets: sequence b has lengths[b] transitions; bootstrap from observation row
// lengths[b] unless step_flags of its last step has kTerminated. A truncated step and a sequence
// cut short by the end of stored data both bootstrap.
#pragma once

#include <cstdint>
#include <vector>

namespace apprentice::replay {

struct SampleBatch {
  uint32_t batch_size = 0;
  uint32_t sequence_length = 0;  // L = n + 1 observation rows
  uint32_t obs_dim = 0;
  uint32_t act_dim = 0;
  std::vector<uint64_t> keys;  // key of each sequence's first step (for priority updates)
  std::vector<float> probabilities;
  std::vector<float> importance_weights;  // normalised by their maximum (≤ 1)
  std::vector<uint8_t> is_demo;
  std::vector<uint32_t> lengths;
  std::vector<uint64_t> policy_versions;
  std::vector<float> observations;
  std::vector<float> actions;
  std::vector<float> rewards;
  std::vector<float> dense_rewards;
  std::vector<float> behaviour_log_probs;  // empty unless the table stores them
  std::vector<uint8_t> step_flags;
  double beta = 1.0;  // β used for the importance weights

  // Sizes every array for b sequences and zero-fills (keeps capacity between calls).
  void Resize(uint32_t b, uint32_t seq_len, uint32_t od, uint32_t ad, bool with_log_probs) {
    batch_size = b;
    sequence_length = seq_len;
    obs_dim = od;
    act_dim = ad;
    const size_t n = seq_len - 1;
    keys.assign(b, 0);
    probabilities.assign(b, 0.0f);
    importance_weights.assign(b, 0.0f);
    is_demo.assign(b, 0);
    lengths.assign(b, 0);
    policy_versions.assign(b, 0);
    observations.assign(size_t{b} * seq_len * od, 0.0f);
    actions.assign(size_t{b} * n * ad, 0.0f);
    rewards.assign(size_t{b} * n, 0.0f);
    dense_rewards.assign(size_t{b} * n, 0.0f);
    behaviour_log_probs.assign(with_log_probs ? size_t{b} * n : 0, 0.0f);
    step_flags.assign(size_t{b} * n, 0);
  }
};

}  // namespace apprentice::replay
