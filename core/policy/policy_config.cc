#include "core/policy/policy_config.h"

#include "core/common/error.h"

namespace apprentice::policy {

PolicyKind KindForAlgorithm(const std::string& algorithm, const std::string& source) {
  if (algorithm == "ddpgfd" || algorithm == "ddpg" || algorithm == "td3")
    return PolicyKind::kDeterministic;
  if (algorithm == "pofd-ppo" || algorithm == "pofd-trpo" || algorithm == "ppo" ||
      algorithm == "trpo" || algorithm == "gail" || algorithm == "bc")
    return PolicyKind::kGaussian;
  throw Error(ErrorCode::kConfig,
              source + ": field 'algorithm': unknown algorithm '" + algorithm +
                  "' (ddpgfd, ddpg, td3, pofd-ppo, pofd-trpo, ppo, trpo, gail, bc)");
}

namespace {
nets::Activation ReadActivation(const Config& config, const std::string& key,
                                const std::string& fallback) {
  const auto name =
      config.Get<std::string>(key, fallback, {"hidden activation: relu | tanh | ... (nets)"});
  try {
    return nets::ParseActivation(name);
  } catch (const Error& e) {
    throw Error(ErrorCode::kConfig, config.source() + ": field '" + key + "': " + e.what());
  }
}
}  // namespace

PolicyConfig ReadPolicyConfig(const Config& config, const envs::EnvSpec& spec) {
  PolicyConfig out;
  const std::string algorithm = config.Get<std::string>("algorithm", "ddpgfd");
  out.kind = KindForAlgorithm(algorithm, config.source());
  if (config.Has("policy.kind")) {
    const auto kind = config.Get<std::string>(
        "policy.kind", KeyDoc{"deterministic | gaussian (default: the algorithm's)"});
    if (kind == "deterministic")
      out.kind = PolicyKind::kDeterministic;
    else if (kind == "gaussian")
      out.kind = PolicyKind::kGaussian;
    else
      throw Error(ErrorCode::kConfig,
                  config.source() + ": field 'policy.kind': expected deterministic or gaussian");
  }
  const bool det = out.kind == PolicyKind::kDeterministic;
  const auto hidden = config.Get<std::vector<int>>(
      "policy.hidden", det ? std::vector<int>{256, 256} : std::vector<int>{64, 64},
      {"hidden widths of the policy MLP (deterministic [256, 256], gaussian [64, 64])"});
  for (int h : hidden)
    if (h <= 0 || h > 8192)
      throw Error(ErrorCode::kConfig,
                  config.source() + ": field 'policy.hidden': widths must be in [1, 8192]");
  const auto activation = ReadActivation(config, "policy.activation", det ? "relu" : "tanh");
  out.normalise_observations = config.Get<bool>("policy.normalise_observations", !det,
                                                {"running mean/std normalisation of observations"});
  out.normaliser_min_std = config.Get<float>(
      "policy.normaliser_min_std", 0.0f,
      {"floor of the standard deviation the normaliser divides by, in observation units (0: none; "
       "Andrychowicz et al. 2017 use 0.01)",
       0});
  if (det) {
    auto& d = out.deterministic;
    d.obs_dim = spec.obs_dim;
    d.act_dim = spec.act_dim;
    d.hidden = hidden;
    d.activation = activation;
    d.action_low = spec.act_low;
    d.action_high = spec.act_high;
    d.output_init_scale = config.Get<float>("policy.output_init_scale", 3e-3f,
                                            {"uniform init bound of the output layer", 0});
  } else {
    auto& g = out.gaussian;
    g.obs_dim = spec.obs_dim;
    g.act_dim = spec.act_dim;
    g.hidden = hidden;
    g.activation = activation;
    const auto mode = config.Get<std::string>("policy.log_std_mode", "state-independent",
                                              {"state-independent | state-dependent log σ"});
    if (mode == "state-independent")
      g.log_std_mode = nets::LogStdMode::kStateIndependent;
    else if (mode == "state-dependent")
      g.log_std_mode = nets::LogStdMode::kStateDependent;
    else
      throw Error(
          ErrorCode::kConfig,
          config.source() +
              ": field 'policy.log_std_mode': expected state-independent or state-dependent");
    g.initial_log_std =
        config.Get<float>("policy.initial_log_std", -0.5f, {"initial log σ of the Gaussian"});
    g.output_init_scale = config.Get<float>("policy.output_init_scale", 0.01f,
                                            {"uniform init bound of the output layer", 0});
  }
  return out;
}

}  // namespace apprentice::policy
