#include "learner/learner.h"

#include "core/common/error.h"
#include "learner/ddpgfd/ddpgfd_learner.h"
#include "learner/ddpgfd/settings.h"
#include "learner/pofd/on_policy_learner.h"
#include "learner/pofd/settings.h"

namespace apprentice::learner {
namespace {

Error UnknownAlgorithm(const Config& config, const std::string& algorithm) {
  return Error(ErrorCode::kConfig, config.source() + ": field 'algorithm': no learner for '" + algorithm +
                                       "' in this build (have: ddpgfd, ddpg, td3, pofd-ppo, pofd-trpo, "
                                       "ppo, trpo, gail, bc)");
}

}  // namespace

bool HasLearnerFor(const std::string& algorithm) {
  return ddpgfd::IsDdpgFamily(algorithm) || pofd::IsOnPolicyAlgorithm(algorithm);
}

LearnerPlan PlanLearner(const Config& config) {
  LearnerPlan plan;
  plan.algorithm = config.Get<std::string>("algorithm");
  if (ddpgfd::IsDdpgFamily(plan.algorithm)) {
    plan.needs_discriminator_process = ddpgfd::ReadDdpgfdSettings(config).shaping.uses_discriminator();
  } else if (pofd::IsOnPolicyAlgorithm(plan.algorithm)) {
    const pofd::OnPolicySettings s = pofd::ReadOnPolicySettings(config);
    plan.needs_discriminator_process =
        s.uses_discriminator() && s.discriminator == pofd::DiscriminatorSource::kTopic;
  } else {
    throw UnknownAlgorithm(config, plan.algorithm);
  }
  return plan;
}

void RunLearner(dds::Node& node, const Config& config, const LearnerOptions& options) {
  const std::string algorithm = config.Get<std::string>("algorithm");
  if (ddpgfd::IsDdpgFamily(algorithm)) return ddpgfd::RunDdpgfdLearner(node, config, options);
  if (pofd::IsOnPolicyAlgorithm(algorithm)) {
    pofd::RunOnPolicyLearner(node, config, options.resume);
    return;
  }
  throw UnknownAlgorithm(config, algorithm);
}

}  // namespace apprentice::learner
