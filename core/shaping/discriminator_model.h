// The discriminator D(s, a) as every process of a run builds it: the network (nets::Discriminator,
// whose logit l is that of P(expert | s, a); see reward_shaping.h for how −log D_w follows), the
// running normaliser of its stacked input [s; a], and the input preparation both sides must
// share: actions are clipped to the task's bounds (a Gaussian policy's raw samples can lie far
// outside, which would make policy pairs trivially separable) and, for discrete tasks, replaced
// by the centre of their bin (the action the environment actually took).
//
// Config (shared by the discriminator server and the learners, read from the run config):
//   discriminator.hidden      hidden widths [100, 100]
//   discriminator.activation  tanh | relu [tanh]
// Not thread-safe.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/common/config.h"
#include "core/dds/topics.h"
#include "core/envs/env.h"
#include "core/nets/discriminator.h"
#include "core/nets/normaliser.h"

namespace apprentice::shaping {

// Throws Error(kConfig) naming the field on a bad value.
nets::DiscriminatorSpec ReadDiscriminatorSpec(const Config& config, const envs::EnvSpec& env);

class DiscriminatorModel {
 public:
  DiscriminatorModel() = default;
  DiscriminatorModel(const nets::DiscriminatorSpec& spec, const envs::EnvSpec& env, uint64_t seed);

  int obs_dim() const { return spec_.obs_dim; }
  int act_dim() const { return spec_.act_dim; }
  int input_dim() const { return spec_.obs_dim + spec_.act_dim; }

  // Writes the prepared, NOT normalised input [s; clip(a)] ((obs+act) x B) into out.
  // obs: obs_dim x B, act: act_dim x B (columns are samples).
  void PrepareInput(const nets::MatrixRef& obs, const nets::MatrixRef& act,
                    nets::Matrix& out) const;
  // Expert logits (1 x B) of prepared inputs, after normalisation with normaliser(). The view is
  // valid until the next call. The network's last Forward is this one (for Backward).
  nets::ConstRowVectorMap LogitsOfPrepared(const nets::MatrixRef& prepared);
  // PrepareInput + LogitsOfPrepared.
  nets::ConstRowVectorMap Logits(const nets::MatrixRef& obs, const nets::MatrixRef& act);

  nets::Discriminator& net() { return net_; }
  const nets::Discriminator& net() const { return net_; }
  nets::RunningNormaliser& normaliser() { return normaliser_; }
  const nets::RunningNormaliser& normaliser() const { return normaliser_; }
  const nets::DiscriminatorSpec& spec() const { return spec_; }

  // Loads weights and normaliser from a received sample. Throws Error(kLayoutMismatch) when the
  // weights belong to another network (the old weights stay).
  void Load(const dds::DiscriminatorWeights& msg);

 private:
  nets::DiscriminatorSpec spec_;
  std::vector<float> low_, high_;
  bool discrete_ = false;
  int num_actions_ = 0;
  nets::Discriminator net_;
  nets::RunningNormaliser normaliser_;
  nets::Matrix prepared_, normalised_;
};

}  // namespace apprentice::shaping
