// The arithmetic of a DDPGfD update that does not involve a network, as free functions so the
// tests can check them against hand-computed values.
//
// A batch (core/replay/sample_batch.h) holds B sequences; sequence b has m = lengths[b] ≤ n
// transitions, observation rows 0..m, and bootstraps from row m unless its last step carries
// kStepTerminated (only a sequence's last step can end an episode; truncation bootstraps).
//   1-step target  y1_b = r_b0 + γ · [step 0 not terminated] · Q'(s_b1, π'(s_b1))
//   n-step target  yn_b = Σ_{i<m} γ^i r_bi + γ^m · [step m−1 not terminated] · Q'(s_bm, π'(s_bm))
//   priority       p_b  = δ²_b + λ3 · |∇a Q(s_b0, π(s_b0))|² + ε
// where δ²_b is the sample's unweighted critic loss term (y1 − Q)² + λ1 (yn − Q)² (just the 1-step
// TD error squared when the n-step loss is off).
#pragma once

#include <cstdint>
#include <random>
#include <span>
#include <vector>

#include "core/nets/tensor.h"
#include "core/replay/sample_batch.h"

namespace apprentice::learner::ddpgfd {

// obs0: obs_dim × B (row 0 of each sequence), act0: act_dim × B (first action), next:
// obs_dim × B (row 1) or, with_n, obs_dim × 2B (row 1 then row lengths[b]).
void GatherInputs(const replay::SampleBatch& batch, bool with_n, nets::Matrix& obs0,
                  nets::Matrix& act0, nets::Matrix& next);

// rewards: B × (L−1) row-major (the batch's own, or shaped ones). q_next: 1 × B, or 1 × 2B
// with_n (Q' at the columns GatherInputs put in `next`). yn is left untouched without with_n.
void ComputeTargets(const replay::SampleBatch& batch, std::span<const float> rewards, float gamma,
                    bool with_n, const nets::RowVectorRef& q_next, nets::RowVector& y1,
                    nets::RowVector& yn);

// True when the last step of sequence b terminated the episode.
bool LastStepTerminated(const replay::SampleBatch& batch, uint32_t b);

// out_b = delta_sq_b + lambda3 · |grad_a column b|² + epsilon.
void ComputePriorities(const nets::RowVectorRef& delta_sq, const nets::MatrixRef& grad_a,
                       float lambda3, float epsilon, std::vector<float>& out);

// mask_b = 1 for demonstration samples where (without the filter, always) Q(s, a_demo) > Q(s,
// π(s)). Returns the number of samples the mask keeps.
int QFilterMask(std::span<const uint8_t> is_demo, const nets::RowVectorRef& q_demo,
                const nets::RowVectorRef& q_pi, bool use_filter, std::vector<uint8_t>& mask);

// TD3 target policy smoothing: a ← clip(a + clip(σ·h·N(0,1), −c·h, c·h), low, high), with h half
// the action range per dimension (σ and c are relative to it).
void SmoothTargetActions(nets::Matrix& actions, const nets::Vector& low, const nets::Vector& high,
                         float sigma, float clip, std::mt19937_64& rng);

}  // namespace apprentice::learner::ddpgfd
