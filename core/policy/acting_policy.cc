#include "core/policy/acting_policy.h"

#include <algorithm>

#include "core/common/error.h"
#include "core/nets/serialisation.h"
#include "core/policy/observation_normaliser.h"

namespace apprentice::policy {

ActingPolicy::ActingPolicy(const PolicyConfig& config, uint64_t seed) : config_(config) {
  if (config_.kind == PolicyKind::kDeterministic) {
    deterministic_ = nets::DeterministicPolicy(config_.deterministic, seed);
  } else {
    gaussian_ = nets::GaussianPolicy(config_.gaussian, seed);
  }
  normaliser_ = MakeObservationNormaliser(config_, obs_dim());
}

int ActingPolicy::obs_dim() const {
  return config_.kind == PolicyKind::kDeterministic ? config_.deterministic.obs_dim
                                                    : config_.gaussian.obs_dim;
}
int ActingPolicy::act_dim() const {
  return config_.kind == PolicyKind::kDeterministic ? config_.deterministic.act_dim
                                                    : config_.gaussian.act_dim;
}
nets::Parameters& ActingPolicy::parameters() {
  return config_.kind == PolicyKind::kDeterministic ? deterministic_.parameters()
                                                    : gaussian_.parameters();
}
const nets::Parameters& ActingPolicy::parameters() const {
  return config_.kind == PolicyKind::kDeterministic ? deterministic_.parameters()
                                                    : gaussian_.parameters();
}

void ActingPolicy::Load(std::string_view layout, uint64_t layout_hash,
                        std::span<const float> values, const nets::NormaliserState* obs_stats) {
  nets::ImportWeights(layout, layout_hash, values, parameters(), "policy weights");
  if (config_.normalise_observations && obs_stats != nullptr && obs_stats->count > 0)
    normaliser_.SetState(*obs_stats);
}

void ActingPolicy::Act(std::span<const float> obs, int k, bool deterministic, std::mt19937_64& rng,
                       std::span<float> actions, std::span<float> log_probs) {
  const int n = obs_dim(), m = act_dim();
  if (static_cast<int64_t>(obs.size()) != int64_t{k} * n ||
      static_cast<int64_t>(actions.size()) != int64_t{k} * m)
    throw Error(ErrorCode::kInvalidArgument, "ActingPolicy::Act: buffer sizes do not match k");
  // Row-major k × n is column-major n × k: one sample per column, as the nets expect.
  nets::ConstMatrixMap raw(obs.data(), n, k);
  if (config_.normalise_observations) {
    normaliser_.Normalise(raw, normalised_);
  } else {
    normalised_ = raw;  // a copy into a buffer sized once
  }
  const nets::Matrix* input = &normalised_;
  nets::MatrixMap out(actions.data(), m, k);
  if (config_.kind == PolicyKind::kDeterministic) {
    out = deterministic_.Forward(*input);
    return;
  }
  gaussian_.Forward(*input);
  if (deterministic) {
    out = gaussian_.mean();
  } else {
    gaussian_.Sample(rng, sampled_);
    out = sampled_;
  }
  if (!log_probs.empty()) {
    if (static_cast<int>(log_probs.size()) != k)
      throw Error(ErrorCode::kInvalidArgument, "ActingPolicy::Act: log_probs must have k entries");
    gaussian_.LogProb(out, log_probs_);
    std::copy(log_probs_.data(), log_probs_.data() + k, log_probs.begin());
  }
}

}  // namespace apprentice::policy
