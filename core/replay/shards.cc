#include "core/replay/shards.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "core/common/error.h"

namespace apprentice::replay {

int ReadReplayShards(const Config& config) {
  return config.Get<int>(
      "replay.shards", 1,
      KeyDoc{"replay servers, each owning one shard; actor i feeds shard i mod shards, the "
             "learner samples all of them by priority mass (replay_server/README.md, Shards)",
             1, kMaxReplayShards});
}

const std::vector<std::string>& ShardTopics() {
  static const std::vector<std::string> kTopics = {
      "apprentice_trajectory", "apprentice_sample_request", "apprentice_sample_reply",
      "apprentice_priority_update"};
  return kTopics;
}

std::string ShardPartition(const std::string& run, int shard, int count) {
  return count <= 1 ? run : run + "/replay-" + std::to_string(shard);
}

std::string ShardSenderId(const std::string& replay_id, int shard, int count) {
  return count <= 1 ? replay_id : replay_id + "-" + std::to_string(shard);
}

int ShardOfActor(int index, int count) { return count <= 1 ? 0 : index % count; }

std::map<std::string, std::vector<std::string>> ShardServerPartitions(const std::string& run,
                                                                      int shard, int count) {
  std::map<std::string, std::vector<std::string>> out;
  if (count <= 1) return out;
  for (const std::string& t : ShardTopics()) out[t] = {ShardPartition(run, shard, count)};
  return out;
}

std::string ShardCheckpointPath(const std::string& path, int shard, int count) {
  if (count <= 1 || path.empty()) return path;
  const std::filesystem::path p(path);
  std::filesystem::path out = p.parent_path() / p.stem();
  out += "-";  // apart: GCC 12 warns (-Wrestrict) on "-" + std::to_string(...)
  out += std::to_string(shard);
  out += p.extension();
  return out.string();
}

std::vector<uint32_t> SplitByMass(const std::vector<double>& masses, uint32_t batch,
                                  std::mt19937_64& rng) {
  double total = 0;
  for (double m : masses) {
    if (!std::isfinite(m) || m < 0)
      throw Error(ErrorCode::kInvalidArgument, "shard split: a mass is negative or not finite");
    total += m;
  }
  if (masses.empty() || !(total > 0))
    throw Error(ErrorCode::kInvalidArgument, "shard split: the masses sum to zero");
  // Sequential binomials: shard k takes Binomial(left, m_k / mass left) of the rows left; the
  // last shard with a positive mass takes the rest (so rounding never hands a row to a shard
  // without mass).
  size_t last = 0;
  for (size_t k = 0; k < masses.size(); ++k)
    if (masses[k] > 0) last = k;
  std::vector<uint32_t> counts(masses.size(), 0);
  uint32_t left = batch;
  double mass_left = total;
  for (size_t k = 0; k <= last && left > 0; ++k) {
    if (k == last) {
      counts[k] = left;
      break;
    }
    if (masses[k] <= 0) continue;
    const double p = std::clamp(masses[k] / mass_left, 0.0, 1.0);
    std::binomial_distribution<uint32_t> draw(left, p);
    counts[k] = draw(rng);
    left -= counts[k];
    mass_left -= masses[k];
  }
  return counts;
}

void UnionImportanceWeights(const UnionMix& mix, double beta, SampleBatch* batch) {
  const size_t b = batch->batch_size;
  if (batch->probabilities.size() != b || batch->is_demo.size() != b)
    throw Error(ErrorCode::kInvalidArgument, "union weights: rows and arrays disagree");
  if (!(mix.total_mass > 0) || mix.demo_share < 0 || mix.demo_share > 1 ||
      (mix.demo_share > 0 && !(mix.demo_mass > 0)))
    throw Error(ErrorCode::kInvalidArgument, "union weights: masses or demo share out of range");
  batch->importance_weights.assign(b, 1.0f);
  batch->beta = beta;
  // w_i ∝ P(i)^−β: the largest weight belongs to the least probable row.
  double p_min = 0;
  for (size_t i = 0; i < b; ++i) {
    const double w = batch->probabilities[i];
    double p = (1.0 - mix.demo_share) * w / mix.total_mass;
    if (batch->is_demo[i] != 0 && mix.demo_share > 0) p += mix.demo_share * w / mix.demo_mass;
    batch->probabilities[i] = static_cast<float>(p);
    if (p > 0 && (p_min == 0 || p < p_min)) p_min = p;
  }
  if (p_min <= 0) return;
  for (size_t i = 0; i < b; ++i) {
    const double p = batch->probabilities[i];
    if (p > 0) batch->importance_weights[i] = static_cast<float>(std::pow(p / p_min, -beta));
  }
}

namespace {
template <typename T>
void AppendSpan(const std::vector<T>& from, size_t row, size_t width, std::vector<T>& to) {
  if (width == 0) return;
  to.insert(to.end(), from.begin() + static_cast<std::ptrdiff_t>(row * width),
            from.begin() + static_cast<std::ptrdiff_t>((row + 1) * width));
}
}  // namespace

void AppendRow(const SampleBatch& from, uint32_t row, SampleBatch* to) {
  if (row >= from.batch_size)
    throw Error(ErrorCode::kInvalidArgument, "append row: row past the batch");
  if (to->batch_size == 0 && to->keys.empty()) {
    to->sequence_length = from.sequence_length;
    to->obs_dim = from.obs_dim;
    to->act_dim = from.act_dim;
  } else if (to->sequence_length != from.sequence_length || to->obs_dim != from.obs_dim ||
             to->act_dim != from.act_dim) {
    throw Error(ErrorCode::kInvalidArgument, "append row: batches of different shapes");
  }
  const size_t n = from.sequence_length - 1;
  to->keys.push_back(from.keys[row]);
  to->probabilities.push_back(from.probabilities[row]);
  to->importance_weights.push_back(from.importance_weights[row]);
  to->is_demo.push_back(from.is_demo[row]);
  to->lengths.push_back(from.lengths[row]);
  to->policy_versions.push_back(from.policy_versions[row]);
  AppendSpan(from.observations, row, size_t{from.sequence_length} * from.obs_dim, to->observations);
  AppendSpan(from.actions, row, n * from.act_dim, to->actions);
  AppendSpan(from.rewards, row, n, to->rewards);
  AppendSpan(from.dense_rewards, row, n, to->dense_rewards);
  if (!from.behaviour_log_probs.empty())
    AppendSpan(from.behaviour_log_probs, row, n, to->behaviour_log_probs);
  AppendSpan(from.step_flags, row, n, to->step_flags);
  ++to->batch_size;
}

}  // namespace apprentice::replay
