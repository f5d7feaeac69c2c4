#include "learner/learner.h"

#include "core/common/error.h"
#include "learner/ddpgfd/ddpgfd_learner.h"
#include "learner/ddpgfd/settings.h"
#include "learner/pofd/on_policy_learner.h"

namespace apprentice::learner {

bool HasLearnerFor(const std::string& algorithm) {
  return ddpgfd::IsDdpgFamily(algorithm) || pofd::IsOnPolicyAlgorithm(algorithm);
}

void RunLearner(dds::Node& node, const Config& config, const LearnerOptions& options) {
  const std::string algorithm = config.Get<std::string>("algorithm");
  if (ddpgfd::IsDdpgFamily(algorithm)) return ddpgfd::RunDdpgfdLearner(node, config, options);
  if (pofd::IsOnPolicyAlgorithm(algorithm)) {
    pofd::RunOnPolicyLearner(node, config, options.resume);
    return;
  }
  throw Error(ErrorCode::kConfig, config.source() + ": field 'algorithm': no learner for '" + algorithm +
                                      "' in this build (have: ddpgfd, ddpg, td3)");
}

}  // namespace apprentice::learner
