// Replay shards: N replay servers, each owning one shard of the run's replay data
// (replay_server/README.md, "Shards"). What every process agrees on lives here: the shard count
// (`replay.shards`), which shard an actor feeds, the DDS partition and sender id of each shard,
// and the learner's arithmetic for sampling the union of the shards (split of a batch by
// priority mass, importance weights against the union, routing of priority updates).
//
// With one shard (the default) nothing changes: the run's partition, sender id dds.replay_id,
// the replay server's own weights.
#pragma once

#include <cstdint>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "core/common/config.h"
#include "core/replay/sample_batch.h"

namespace apprentice::replay {

inline constexpr int kMaxReplayShards = 64;

// replay.shards (1..kMaxReplayShards). Error(kConfig) naming the field otherwise.
int ReadReplayShards(const Config& config);

// The topics a shard's endpoints carry in the shard's own partition: trajectory chunks, sample
// requests and replies, priority updates.
const std::vector<std::string>& ShardTopics();

// Shard k's partition: "<run>/replay-<k>" (count > 1); the run's own partition (count 1).
std::string ShardPartition(const std::string& run, int shard, int count);
// Shard k's sender id: "<replay_id>-<k>" (count > 1), else replay_id itself.
std::string ShardSenderId(const std::string& replay_id, int shard, int count);
// The shard actor `index` feeds: index mod count.
int ShardOfActor(int index, int count);
// NodeOptions::topic_partitions of shard k's replay server (empty for one shard).
std::map<std::string, std::vector<std::string>> ShardServerPartitions(const std::string& run,
                                                                      int shard, int count);
// A shard's checkpoint: "<stem>-<k><ext>" of the configured path (count > 1); "" stays "".
std::string ShardCheckpointPath(const std::string& path, int shard, int count);

// How many of `batch` rows each shard contributes: one multinomial draw over the shards'
// masses, so that the combined batch is `batch` independent draws from the union's
// distribution. Masses must be finite and ≥ 0 with a positive sum (Error otherwise).
std::vector<uint32_t> SplitByMass(const std::vector<double>& masses, uint32_t batch,
                                  std::mt19937_64& rng);

// The union's sampling distribution, as one server samples its table: a share `demo_share` of
// the rows drawn from the demonstrations by priority (min_demo_fraction; demo_mass = Σ p^α over
// them), the rest from all rows by priority (total_mass = Σ_k m_k over the shards).
struct UnionMix {
  double total_mass = 0;
  double demo_mass = 0;
  double demo_share = 0;
};

// Importance weights of a combined batch against the union. On entry batch->probabilities holds
// each row's selection weight p_i^α (the shard's reply probability times the mass it was drawn
// from); on exit the row's probability in the union,
//   P(i) = demo_share · [demo] p_i^α / demo_mass + (1 − demo_share) · p_i^α / total_mass,
// and its weight w_i = (|U| · P(i))^−β normalised by the batch's largest (|U| cancels; one
// server normalises by its table's largest instead). Sets batch->beta.
void UnionImportanceWeights(const UnionMix& mix, double beta, SampleBatch* batch);

// Appends row `row` of `from` to `to` (same shape). Why row by row: a combined batch takes a
// multinomial number of rows from each shard's buffered reply.
void AppendRow(const SampleBatch& from, uint32_t row, SampleBatch* to);

}  // namespace apprentice::replay
