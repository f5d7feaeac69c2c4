#include "learner/weights_publisher.h"

#include "core/dds/sequence.h"

namespace apprentice::learner {

WeightsPublisher::WeightsPublisher(dds::Node& node, std::string algorithm)
    : writer_(node), algorithm_(std::move(algorithm)) {}

bool WeightsPublisher::Publish(const nets::Parameters& policy, const nets::NormaliserState* obs_stats,
                               uint64_t version, uint64_t learner_updates, uint64_t env_steps) {
  values_.assign(policy.value_data(), policy.value_data() + policy.size());
  std::string layout = policy.layout().ToString();
  dds::PolicyWeights msg{};
  msg.version = version;
  dds::SetString(msg.algorithm, algorithm_);
  msg.layout_hash = policy.layout().Hash();
  msg.layout = layout.data();
  dds::Borrow(msg.parameters, values_);
  if (obs_stats != nullptr && obs_stats->count > 0) {
    mean_ = obs_stats->mean;
    var_ = obs_stats->var;
    msg.obs_count = obs_stats->count;
  } else {
    mean_.clear();
    var_.clear();
    msg.obs_count = 0;
  }
  dds::Borrow(msg.obs_mean, mean_);
  dds::Borrow(msg.obs_var, var_);
  msg.learner_updates = learner_updates;
  msg.env_steps = env_steps;
  const bool ok = writer_.Write(msg) == dds::WriteResult::kOk;
  if (ok) ++published_;
  return ok;
}

}  // namespace apprentice::learner
