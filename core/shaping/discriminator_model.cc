#include "core/shaping/discriminator_model.h"

#include <algorithm>

#include "core/common/error.h"
#include "core/dds/sequence.h"
#include "core/nets/serialisation.h"

namespace apprentice::shaping {

nets::DiscriminatorSpec ReadDiscriminatorSpec(const Config& config, const envs::EnvSpec& env) {
  nets::DiscriminatorSpec spec;
  spec.obs_dim = env.obs_dim;
  spec.act_dim = env.act_dim;
  spec.hidden = config.Get<std::vector<int>>("discriminator.hidden", spec.hidden, {"D's MLP widths (POfD: 100 hidden units)"});
  if (spec.hidden.empty())
    throw Error(ErrorCode::kConfig,
                config.source() + ": field 'discriminator.hidden': needs at least one layer");
  for (int w : spec.hidden)
    if (w <= 0 || w > 4096)
      throw Error(ErrorCode::kConfig,
                  config.source() + ": field 'discriminator.hidden': widths must be in 1..4096");
  try {
    spec.activation =
        nets::ParseActivation(config.Get<std::string>("discriminator.activation", "tanh", {"D's hidden activation"}));
  } catch (const Error& e) {
    throw Error(ErrorCode::kConfig,
                config.source() + ": field 'discriminator.activation': " + e.what());
  }
  return spec;
}

DiscriminatorModel::DiscriminatorModel(const nets::DiscriminatorSpec& spec,
                                       const envs::EnvSpec& env, uint64_t seed)
    : spec_(spec),
      low_(env.act_low),
      high_(env.act_high),
      discrete_(env.discrete),
      num_actions_(env.num_actions),
      net_(spec, seed),
      normaliser_(spec.obs_dim + spec.act_dim) {
  if (spec.obs_dim != env.obs_dim || spec.act_dim != env.act_dim)
    throw Error(ErrorCode::kInvalidArgument, "DiscriminatorModel: spec and task dimensions differ");
}

void DiscriminatorModel::PrepareInput(const nets::MatrixRef& obs, const nets::MatrixRef& act,
                                      nets::Matrix& out) const {
  if (obs.rows() != spec_.obs_dim || act.rows() != spec_.act_dim || obs.cols() != act.cols())
    throw Error(ErrorCode::kInvalidArgument,
                "DiscriminatorModel: obs/act shapes do not fit the network");
  out.resize(input_dim(), obs.cols());
  out.topRows(spec_.obs_dim) = obs;
  for (Eigen::Index b = 0; b < act.cols(); ++b) {
    for (int i = 0; i < spec_.act_dim; ++i) {
      float a = std::clamp(act(i, b), low_[i], high_[i]);
      if (discrete_ && num_actions_ > 0)
        a = envs::DiscreteToContinuous(envs::ContinuousToDiscrete(a, num_actions_), num_actions_);
      out(spec_.obs_dim + i, b) = a;
    }
  }
}

nets::ConstRowVectorMap DiscriminatorModel::LogitsOfPrepared(const nets::MatrixRef& prepared) {
  normaliser_.Normalise(prepared, normalised_);
  return net_.Forward(normalised_.topRows(spec_.obs_dim), normalised_.bottomRows(spec_.act_dim));
}

nets::ConstRowVectorMap DiscriminatorModel::Logits(const nets::MatrixRef& obs,
                                                   const nets::MatrixRef& act) {
  PrepareInput(obs, act, prepared_);
  return LogitsOfPrepared(prepared_);
}

void DiscriminatorModel::Load(const dds::DiscriminatorWeights& msg) {
  const auto values = dds::View(msg.parameters);
  nets::ImportWeights(msg.layout == nullptr ? std::string_view() : std::string_view(msg.layout),
                      msg.layout_hash, values, net_.parameters(), "DiscriminatorWeights sample");
  const auto mean = dds::View(msg.input_mean), var = dds::View(msg.input_var);
  if (msg.input_count > 0 && mean.size() == static_cast<size_t>(input_dim()) &&
      var.size() == mean.size()) {
    nets::NormaliserState state;
    state.mean.assign(mean.begin(), mean.end());
    state.var.assign(var.begin(), var.end());
    state.count = msg.input_count;
    normaliser_.SetState(state);
  } else {
    normaliser_ = nets::RunningNormaliser(input_dim());
  }
}

}  // namespace apprentice::shaping
