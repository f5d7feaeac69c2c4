#include "learner/learner.h"

#include <functional>

#include "core/common/error.h"
#include "core/discriminator/settings.h"
#include "core/envs/registry.h"
#include "core/policy/policy_config.h"
#include "learner/ddpgfd/ddpgfd_learner.h"
#include "learner/ddpgfd/settings.h"
#include "learner/pofd/on_policy_learner.h"
#include "learner/pofd/settings.h"

namespace apprentice::learner {
namespace {

Error UnknownAlgorithm(const Config& config, const std::string& algorithm) {
  return Error(ErrorCode::kConfig,
               config.source() + ": field 'algorithm': no learner for '" + algorithm +
                   "' in this build (have: ddpgfd, ddpg, td3, pofd-ppo, pofd-trpo, "
                   "ppo, trpo, gail, bc)");
}

// The learner.* keys `read` asks for when the config's algorithm is `algorithm`.
std::vector<std::string> LearnerKeysOf(const Config& config, const std::string& algorithm,
                                       const std::function<void(const Config&)>& read) {
  Config other = config.Detached();
  other.ApplyOverride("algorithm=" + algorithm);
  try {
    read(other);
  } catch (const Error&) {
    // keys read before the error still count
  }
  std::vector<std::string> keys;
  for (const std::string& k : other.key_log().Keys())
    if (k.rfind("learner.", 0) == 0) keys.push_back(k);
  return keys;
}

}  // namespace

bool HasLearnerFor(const std::string& algorithm) {
  return ddpgfd::IsDdpgFamily(algorithm) || pofd::IsOnPolicyAlgorithm(algorithm);
}

LearnerPlan PlanLearner(const Config& config) {
  LearnerPlan plan;
  plan.algorithm = config.Get<std::string>(
      "algorithm", KeyDoc{"ddpgfd | ddpg | td3 | pofd-ppo | pofd-trpo | ppo | trpo | gail | bc"});
  if (!HasLearnerFor(plan.algorithm)) throw UnknownAlgorithm(config, plan.algorithm);
  plan.shared = runtime::ReadSharedSettings(config);
  const envs::EnvSpec spec =
      envs::MakeEnv(config.Get<std::string>("task.name", KeyDoc{"task (core/envs/registry.h)"}),
                    config.Section("task"))
          ->spec();
  policy::ReadPolicyConfig(config, spec);
  plan.sections = {"run", "dds", "task", "demos", "policy", "budget", "learner"};
  if (ddpgfd::IsDdpgFamily(plan.algorithm)) {
    plan.needs_discriminator_process =
        ddpgfd::ReadDdpgfdSettings(config).shaping.uses_discriminator();
    plan.foreign.push_back({"the on-policy learners (pofd-ppo, pofd-trpo, ppo, trpo, gail, bc)",
                            LearnerKeysOf(config, "pofd-ppo",
                                          [](const Config& c) { pofd::ReadOnPolicySettings(c); })});
  } else {
    const pofd::OnPolicySettings s = pofd::ReadOnPolicySettings(config);
    plan.needs_discriminator_process =
        s.uses_discriminator() && s.discriminator == pofd::DiscriminatorSource::kTopic;
    if (s.uses_discriminator() && s.discriminator == pofd::DiscriminatorSource::kLocal) {
      discriminator::ReadDiscriminatorSettings(config);  // trained inside the learner
      plan.sections.push_back("discriminator");
    }
    plan.foreign.push_back(
        {"the off-policy learners (ddpgfd, ddpg, td3)",
         LearnerKeysOf(config, "ddpgfd", [](const Config& c) { ddpgfd::ReadDdpgfdSettings(c); })});
  }
  return plan;
}

LearnerPlan CheckLearnerConfig(const Config& config) {
  LearnerPlan plan = PlanLearner(config);
  runtime::RejectUnknownSections(config);
  runtime::RejectUnreadKeys(config, plan.sections, plan.foreign);
  return plan;
}

void RunLearner(dds::Node& node, const Config& config, const LearnerOptions& options) {
  const std::string algorithm = config.Get<std::string>("algorithm");
  if (ddpgfd::IsDdpgFamily(algorithm)) return ddpgfd::RunDdpgfdLearner(node, config, options);
  if (pofd::IsOnPolicyAlgorithm(algorithm)) {
    pofd::RunOnPolicyLearner(node, config, options.resume, options.allow_fresh);
    return;
  }
  throw UnknownAlgorithm(config, algorithm);
}

}  // namespace apprentice::learner
