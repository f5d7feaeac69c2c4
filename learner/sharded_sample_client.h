// The learner's view of N replay shards as one replay (core/replay/shards.h): a SampleClient per
// shard, each in its shard's partition, and batches that are samples of the union.
//
// How a batch is made (N > 1), as one server would sample the union of the shards: the shards'
// priority masses m_k = Σ p^α come from their ReplayStats (`<table>.weight_sum`; a shard below
// min_size_to_sample counts as 0, as its server answers NOT_READY). Demonstrations live in
// shard 0 only. A batch of B with min_demo_fraction f takes d = ⌈f·B⌉ rows from the
// demonstrations (shard 0's demonstrations-only stream: the second stream of its client, so
// that the shard hears one request writer of the learner) and splits the other B − d by one
// multinomial draw over the masses, c ~ Multinomial(B − d, m / M). Shard k's rows come from its
// buffered replies (sub-batches of ⌈B / N⌉ rows, prefetched like a single server's batches);
// every row of a reply is an independent draw from that shard, so c_k of them are a sample of
// c_k from shard k. Importance weights are recomputed against the union
// (core/replay/shards.h, UnionImportanceWeights) with β the mass-weighted mean of the β the
// shards report. Pretraining (f = 1) reads the demonstrations stream alone and keeps shard 0's
// own weights: every demonstration is there.
//
// Priority updates return to the owning shard: the client remembers the shard of each row of the
// batch Next() gave last, and SendPriorities() writes one PriorityUpdate per shard.
// With N = 1 everything is passed through: one client, the server's weights, one update.
//
// Thread-safety: one consumer thread (as SampleClient).
#pragma once

#include <chrono>
#include <cstdint>
#include <deque>
#include <memory>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "core/dds/node.h"
#include "core/dds/reader.h"
#include "core/dds/validation.h"
#include "core/dds/writer.h"
#include "core/replay/sample_batch.h"
#include "learner/sample_client.h"

namespace apprentice::learner {

struct ShardedSampleOptions {
  int shards = 1;
  std::string run;  // the run's name (partitions)
  std::string replay_id = "replay";
  uint64_t min_size_to_sample = 0;  // the table's (replay.tables.<t>.min_size_to_sample)
  double beta0 = 1.0;               // β until the shards report theirs
  uint64_t seed = 1;
};

// Per-shard figures, for the learner's stats (extras shard<k>.*).
struct ShardFigures {
  uint64_t rows = 0;           // rows of combined batches taken from this shard
  double expected_rows = 0;    // Σ over batches of B · m_k / M (what the split aims at)
  double mass = 0;             // latest reported mass
  uint64_t priority_keys = 0;  // keys sent back to this shard
};

class ShardedSampleClient {
 public:
  ShardedSampleClient(dds::Node& node, const SampleClientOptions& client_options,
                      ShardedSampleOptions options, SampleSpec spec);
  ~ShardedSampleClient();
  ShardedSampleClient(const ShardedSampleClient&) = delete;
  ShardedSampleClient& operator=(const ShardedSampleClient&) = delete;

  NextStatus Next(replay::SampleBatch* out, std::chrono::milliseconds timeout,
                  std::string* message = nullptr);
  void Reconfigure(const SampleSpec& spec);
  void Close();
  // New priorities of the rows of the batch Next() gave last (same order), each to its shard.
  void SendPriorities(const replay::SampleBatch& batch, const std::vector<float>& priorities,
                      uint64_t learner_updates);

  SampleClientCounters counters() const;  // summed over shards
  double wait_seconds() const;
  int shards() const { return options_.shards; }
  std::vector<ShardFigures> figures() const { return figures_; }

 private:
  struct Pool {  // buffered replies of one stream; rows [offset, front.batch_size) not yet used
    std::deque<replay::SampleBatch> batches;
    uint32_t offset = 0;
    uint64_t rows() const;
  };
  // Fills pool from client until it holds `rows` rows or the deadline passes.
  NextStatus Fill(SampleClient& client, int stream, Pool& pool, uint32_t rows,
                  std::chrono::steady_clock::time_point deadline, std::string* message);
  // Moves `rows` rows of pool to out, each row's probability turned into its selection weight
  // (times `mass`, the mass of the distribution it was drawn from).
  void Take(Pool& pool, uint32_t rows, double mass, int shard, replay::SampleBatch* out);
  void ApplySpec();
  void PollStats();
  std::vector<double> Masses() const;
  double Beta(const std::vector<double>& masses) const;

  ShardedSampleOptions options_;
  SampleSpec spec_;
  // One per shard (min_demo_fraction 0); shard 0's stream 1 reads its demonstrations (N > 1).
  std::vector<std::unique_ptr<SampleClient>> clients_;
  Pool demo_pool_;
  std::vector<std::unique_ptr<dds::Writer<dds::PriorityUpdate>>> priority_writers_;
  std::unique_ptr<dds::Reader<dds::ReplayStats>> stats_reader_;  // N > 1 only
  std::unique_ptr<dds::Validator<dds::ReplayStats>> stats_validator_;
  std::vector<std::string> shard_ids_;
  struct Reported {
    bool seen = false;
    double mass = 0, demo_mass = 0, beta = 1;
    uint64_t size = 0;  // agent steps
  };
  std::vector<Reported> reported_;
  std::vector<Pool> pools_;
  std::vector<int> shard_of_row_;  // of the batch Next() gave last
  std::vector<ShardFigures> figures_;
  std::mt19937_64 rng_;
  double wait_s_ = 0;
  std::vector<uint64_t> keys_;
  std::vector<float> priorities_;
  replay::SampleBatch reply_;
};

}  // namespace apprentice::learner
