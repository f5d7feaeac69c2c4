// Diagonal Gaussian policy for PPO/TRPO/POfD: a ~ N(mean(s), diag(exp(log_std)^2)), unsquashed.
//
// log_std is either a state-independent parameter vector ("pi.log_std", act_dim x 1, the PPO/TRPO
// default) or state-dependent: the MLP then outputs 2*act_dim rows, mean on top and log_std below,
// clamped to [min_log_std, max_log_std] (zero gradient where clamped).
// Batches are columns: obs obs_dim x B; mean, log_std, actions act_dim x B; log-probs and
// entropies 1 x B (summed over action dimensions).
//
// Gradients: Backward takes dL/dlogp and dL/dentropy per sample (what a PPO or POfD loss gives);
// BackwardMeanLogStd takes dL/dmean and dL/dlog_std directly (e.g. from DiagGaussianKl).
// FisherVectorProduct gives TRPO's exact (F + damping I) v at the last Forward's observations.
// Not thread-safe.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include "core/nets/mlp.h"

namespace apprentice::nets {

enum class LogStdMode { kStateIndependent, kStateDependent };

struct GaussianPolicySpec {
  int obs_dim = 0;
  int act_dim = 0;
  std::vector<int> hidden{64, 64};
  Activation activation = Activation::kTanh;
  LogStdMode log_std_mode = LogStdMode::kStateIndependent;
  float initial_log_std = 0.0f;  // state-independent: initial value; dependent: initial bias
  float min_log_std = -20.0f;
  float max_log_std = 2.0f;
  float output_init_scale = 0.01f;  // small initial means, as PPO implementations do
};

class GaussianPolicy {
 public:
  GaussianPolicy() = default;
  GaussianPolicy(const GaussianPolicySpec& spec, uint64_t seed);

  // Computes mean() and log_std() for obs (obs_dim x B).
  void Forward(const MatrixRef& obs);
  const Matrix& mean() const { return mean_; }
  const Matrix& log_std() const { return log_std_; }

  // For the last Forward. out is resized to 1 x B (no allocation at a fixed batch size).
  void LogProb(const MatrixRef& actions, RowVector& out) const;
  void Entropy(RowVector& out) const;
  void Sample(std::mt19937_64& rng, Matrix& actions) const;

  // Accumulates parameter gradients of L given dL/dlogp(actions) and dL/dentropy (1 x B each),
  // for the last Forward.
  void Backward(const MatrixRef& actions, const RowVectorRef& d_logp,
                const RowVectorRef& d_entropy);
  void BackwardMeanLogStd(const MatrixRef& d_mean, const MatrixRef& d_log_std);

  // out = (F + damping I) v, F the Fisher matrix of the policy averaged over the last Forward's
  // batch (the Hessian of mean KL(pi_old || pi) at pi = pi_old), v a flat parameter vector.
  // Exact, via one Jvp and one backward pass; parameter gradients are left untouched.
  void FisherVectorProduct(const Eigen::Ref<const Vector>& v, float damping, Vector& out);

  Parameters& parameters() { return params_; }
  const Parameters& parameters() const { return params_; }
  const Mlp& mlp() const { return mlp_; }
  LogStdMode log_std_mode() const { return spec_.log_std_mode; }
  int obs_dim() const { return spec_.obs_dim; }
  int act_dim() const { return spec_.act_dim; }

 private:
  void BackwardInto(const MatrixRef& d_mean, const MatrixRef& d_log_std, float* grads);

  GaussianPolicySpec spec_;
  Parameters params_;
  Mlp mlp_;
  int log_std_tensor_ = -1;  // state-independent mode only
  Matrix mean_, log_std_, inv_var_;
  Matrix d_mean_, d_log_std_, dy_;
  Vector fvp_grads_;
};

}  // namespace apprentice::nets
