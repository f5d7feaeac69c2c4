// A priority update above TableOptions::max_priority (FLT_MAX, 1e30: a bug or a forged sample)
// is counted as invalid and changes nothing: sampling stays as the valid updates made it.
#include <gtest/gtest.h>

#include <cfloat>
#include <chrono>

#include "replay_server/table.h"
#include "tests/replay/test_util.h"

namespace apprentice::replay {
namespace {

using namespace std::chrono_literals;

TEST(PriorityBounds, UpdatesAboveTheMaximumAreCountedAndIgnored) {
  TableOptions o;
  o.obs_dim = 2;
  o.act_dim = 1;
  o.capacity = 100;
  o.alpha = 1.0;
  o.max_chunk_steps = 10;
  o.max_batch_size = 4096;
  o.max_sequence_length = 2;
  o.max_priority = 100.0;
  Table table(o);
  auto chunk = testing::MakeChunk(2, 1, 4, 0);
  ASSERT_EQ(table.Insert(chunk.view(), 100ms).status, Status::kOk);
  const uint64_t keys[] = {0, 1, 2, 3};
  const float valid[] = {1, 1, 1, 100};
  EXPECT_EQ(table.UpdatePriorities(keys, valid).applied, 4u);
  const uint64_t forged_keys[] = {0, 1, 2};
  const float forged[] = {FLT_MAX, 1e30f, 100.5f};
  const UpdateResult r = table.UpdatePriorities(forged_keys, forged);
  EXPECT_EQ(r.applied, 0u);
  EXPECT_EQ(r.invalid, 3u);
  const TableStats s = table.Stats();
  EXPECT_EQ(s.invalid_priority_updates, 3u);
  EXPECT_DOUBLE_EQ(s.priority_max, 100.0);
  // Key 3 keeps 100 / 103 of the mass: about 97 % of 4000 draws, not ~0 as after a 1e30.
  SampleSpec spec;
  spec.batch_size = 4000;
  spec.sequence_length = 2;
  spec.timeout = 1000ms;
  SampleBatch batch;
  ASSERT_EQ(table.Sample(spec, &batch), Status::kOk);
  size_t key3 = 0;
  for (uint64_t k : batch.keys) key3 += k == 3 ? 1 : 0;
  EXPECT_NEAR(static_cast<double>(key3) / 4000.0, 100.0 / 103.0, 0.02);
}

TEST(PriorityBounds, TheMaximumMustBeFiniteAndAtLeastTheInitialPriority) {
  TableOptions o;
  o.obs_dim = 2;
  o.act_dim = 1;
  o.max_priority = 0.5;  // below initial_priority 1
  EXPECT_ANY_THROW(Table{o});
}

}  // namespace
}  // namespace apprentice::replay
