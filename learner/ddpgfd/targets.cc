#include "learner/ddpgfd/targets.h"

#include <algorithm>
#include <cmath>

#include "core/common/error.h"
#include "proto/trajectory.h"

namespace apprentice::learner::ddpgfd {

void GatherInputs(const replay::SampleBatch& batch, bool with_n, nets::Matrix& obs0, nets::Matrix& act0,
                  nets::Matrix& next) {
  const uint32_t B = batch.batch_size, L = batch.sequence_length, od = batch.obs_dim, ad = batch.act_dim;
  const uint32_t n = L - 1;
  obs0.resize(od, B);
  act0.resize(ad, B);
  next.resize(od, with_n ? 2 * B : B);
  for (uint32_t b = 0; b < B; ++b) {
    const float* rows = batch.observations.data() + size_t{b} * L * od;
    const uint32_t m = batch.lengths[b];
    if (m == 0 || m > n) throw Error(ErrorCode::kInvalidArgument, "sample batch: sequence length out of range");
    std::copy(rows, rows + od, obs0.col(b).data());
    std::copy(rows + od, rows + 2 * od, next.col(b).data());
    if (with_n) std::copy(rows + size_t{m} * od, rows + size_t{m + 1} * od, next.col(B + b).data());
    const float* a = batch.actions.data() + size_t{b} * n * ad;
    std::copy(a, a + ad, act0.col(b).data());
  }
}

bool LastStepTerminated(const replay::SampleBatch& batch, uint32_t b) {
  const uint32_t n = batch.sequence_length - 1;
  return (batch.step_flags[size_t{b} * n + batch.lengths[b] - 1] & apprentice_msg_kStepTerminated) != 0;
}

void ComputeTargets(const replay::SampleBatch& batch, std::span<const float> rewards, float gamma, bool with_n,
                    const nets::RowVectorRef& q_next, nets::RowVector& y1, nets::RowVector& yn) {
  const uint32_t B = batch.batch_size, n = batch.sequence_length - 1;
  if (rewards.size() != size_t{B} * n || q_next.cols() != (with_n ? 2 * B : B))
    throw Error(ErrorCode::kInvalidArgument, "ComputeTargets: sizes do not match the batch");
  y1.resize(B);
  if (with_n) yn.resize(B);
  for (uint32_t b = 0; b < B; ++b) {
    const float* r = rewards.data() + size_t{b} * n;
    const uint8_t* f = batch.step_flags.data() + size_t{b} * n;
    const bool term0 = (f[0] & apprentice_msg_kStepTerminated) != 0;
    y1[b] = r[0] + (term0 ? 0.0f : gamma * q_next[b]);
    if (!with_n) continue;
    const uint32_t m = batch.lengths[b];
    double ret = 0, discount = 1;
    for (uint32_t i = 0; i < m; ++i) {
      ret += discount * r[i];
      discount *= gamma;
    }
    const bool term = (f[m - 1] & apprentice_msg_kStepTerminated) != 0;
    yn[b] = static_cast<float>(ret + (term ? 0.0 : discount * q_next[B + b]));
  }
}

void ComputePriorities(const nets::RowVectorRef& delta_sq, const nets::MatrixRef& grad_a, float lambda3,
                       float epsilon, std::vector<float>& out) {
  const int64_t B = delta_sq.cols();
  if (grad_a.cols() != B) throw Error(ErrorCode::kInvalidArgument, "ComputePriorities: sizes differ");
  out.resize(static_cast<size_t>(B));
  for (int64_t b = 0; b < B; ++b) {
    const float p = delta_sq[b] + lambda3 * grad_a.col(b).squaredNorm() + epsilon;
    // A diverged sample must not poison the server's sum tree: cap it instead.
    out[static_cast<size_t>(b)] = std::isfinite(p) ? std::min(p, 1e6f) : 1e6f;
  }
}

int QFilterMask(std::span<const uint8_t> is_demo, const nets::RowVectorRef& q_demo, const nets::RowVectorRef& q_pi,
                bool use_filter, std::vector<uint8_t>& mask) {
  const size_t B = is_demo.size();
  if (static_cast<size_t>(q_demo.cols()) != B || static_cast<size_t>(q_pi.cols()) != B)
    throw Error(ErrorCode::kInvalidArgument, "QFilterMask: sizes differ");
  mask.assign(B, 0);
  int kept = 0;
  for (size_t b = 0; b < B; ++b) {
    if (is_demo[b] == 0) continue;
    if (use_filter && !(q_demo[static_cast<int64_t>(b)] > q_pi[static_cast<int64_t>(b)])) continue;
    mask[b] = 1;
    ++kept;
  }
  return kept;
}

void SmoothTargetActions(nets::Matrix& actions, const nets::Vector& low, const nets::Vector& high, float sigma,
                         float clip, std::mt19937_64& rng) {
  std::normal_distribution<float> normal(0.0f, 1.0f);
  for (int64_t c = 0; c < actions.cols(); ++c) {
    for (int64_t i = 0; i < actions.rows(); ++i) {
      const float h = 0.5f * (high[i] - low[i]);
      const float noise = std::clamp(sigma * h * normal(rng), -clip * h, clip * h);
      actions(i, c) = std::clamp(actions(i, c) + noise, low[i], high[i]);
    }
  }
}

}  // namespace apprentice::learner::ddpgfd
