// Running observation normaliser: per-dimension mean and variance of everything seen, merged with
// Chan et al.'s parallel formula so actors' statistics can be pooled by the learner and shipped
// back with the weights (PolicyWeights.obs_mean / obs_var / obs_count).
//
// Invariant: mean_, m2_ have dim() entries and describe exactly count() samples; statistics are
// kept in double so merging millions of samples loses nothing. Normalise uses float copies that
// are refreshed on every change. Update/Merge cost O(dim * B) / O(dim). Not thread-safe.
#pragma once

#include <vector>

#include "core/nets/tensor.h"

namespace apprentice::nets {

struct NormaliserState {
  std::vector<float> mean;
  std::vector<float> var;  // population variance (M2 / count)
  double count = 0;
};

class RunningNormaliser {
 public:
  RunningNormaliser() = default;
  // clip bounds the normalised values to [-clip, clip]; epsilon is added to the variance.
  // min_std floors the standard deviation that Normalise divides by (0: no floor). Without one,
  // a dimension that barely varies in the data seen so far (the tool's orientation over a few
  // demonstrations) turns the smallest departure into ±clip; Andrychowicz et al. (2017) floor it
  // at 0.01.
  explicit RunningNormaliser(int dim, float clip = 10.0f, float epsilon = 1e-8f,
                             float min_std = 0.0f);

  void Update(const MatrixRef& batch);  // dim x B, one sample per column
  void Merge(const RunningNormaliser& other);
  // Merges statistics received from another process. Throws Error(kLayoutMismatch) on a wrong
  // dimension.
  void Merge(const NormaliserState& other);
  // out = clip((in - mean) / max(sqrt(var + epsilon), min_std)); identity statistics while
  // count() == 0.
  void Normalise(const MatrixRef& in, Matrix& out) const;

  int dim() const { return static_cast<int>(mean_.size()); }
  double count() const { return count_; }
  const Eigen::VectorXd& mean() const { return mean_; }
  Eigen::VectorXd var() const;  // ones while count() == 0
  NormaliserState state() const;
  // Replaces the statistics (e.g. with those shipped alongside received weights).
  void SetState(const NormaliserState& state);

 private:
  void Combine(const Eigen::VectorXd& mean, const Eigen::VectorXd& m2, double count);
  void Refresh();

  Eigen::VectorXd mean_, m2_;
  double count_ = 0;
  float clip_ = 10.0f, epsilon_ = 1e-8f, min_std_ = 0.0f;
  Vector shift_, inv_std_;  // float copies for Normalise
};

}  // namespace apprentice::nets
