#include "learner/learner.h"

#include "core/common/error.h"
#include "learner/ddpgfd/ddpgfd_learner.h"
#include "learner/ddpgfd/settings.h"

namespace apprentice::learner {

bool HasLearnerFor(const std::string& algorithm) { return ddpgfd::IsDdpgFamily(algorithm); }

void RunLearner(dds::Node& node, const Config& config, const LearnerOptions& options) {
  const std::string algorithm = config.Get<std::string>("algorithm");
  if (ddpgfd::IsDdpgFamily(algorithm)) return ddpgfd::RunDdpgfdLearner(node, config, options);
  // pofd-ppo, pofd-trpo, ppo, trpo, gail, bc: learner/pofd/ adds its dispatch here.
  throw Error(ErrorCode::kConfig, config.source() + ": field 'algorithm': no learner for '" + algorithm +
                                      "' in this build (have: ddpgfd, ddpg, td3)");
}

}  // namespace apprentice::learner
