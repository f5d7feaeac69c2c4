#include "replay_server/sum_tree.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "core/common/error.h"

namespace apprentice::replay {
namespace {

TEST(SumTreeTest, SetRangeEqualsSetOnEachSlotBitForBit) {
  const size_t n = 1000;
  SumTree ranged(n), single(n);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 5.0);
  for (int round = 0; round < 300; ++round) {
    const size_t begin = rng() % n;
    const size_t end = std::min(n, begin + rng() % 70);  // empty, within a block, across blocks
    const double value = round % 5 == 0 ? 0.0 : u(rng);
    ranged.SetRange(begin, end, value);
    for (size_t s = begin; s < end; ++s) single.Set(s, value);
  }
  for (size_t end = 0; end <= n; ++end) ASSERT_EQ(ranged.PrefixSum(end), single.PrefixSum(end));
  ASSERT_EQ(ranged.Total(), single.Total());
  for (double q = 0.0; q < 1.0; q += 0.01) {
    EXPECT_EQ(ranged.Find(q * ranged.Total()), single.Find(q * single.Total()));
  }
  EXPECT_THROW(ranged.SetRange(10, 1001, 1.0), Error);
  EXPECT_THROW(ranged.SetRange(10, 9, 1.0), Error);
  EXPECT_THROW(ranged.SetRange(0, 1, -1.0), Error);
}

TEST(SumTreeTest, PrefixSumsMatchBruteForce) {
  const size_t n = 1000;  // not a multiple of the block size, not a power of two
  SumTree tree(n);
  std::vector<double> v(n, 0.0);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 5.0);
  for (int round = 0; round < 5000; ++round) {
    const size_t slot = rng() % n;
    v[slot] = round % 7 == 0 ? 0.0 : u(rng);
    tree.Set(slot, v[slot]);
  }
  double sum = 0.0;
  for (size_t end = 0; end <= n; ++end) {
    EXPECT_NEAR(tree.PrefixSum(end), sum, 1e-3) << end;
    if (end < n) sum += static_cast<float>(v[end]);
  }
  EXPECT_NEAR(tree.Total(), sum, 1e-3);
  EXPECT_NEAR(tree.RangeSum(100, 300), tree.PrefixSum(300) - tree.PrefixSum(100), 1e-9);
}

TEST(SumTreeTest, FindInvertsPrefixSumAndSkipsZeros) {
  SumTree tree(40);
  tree.Set(3, 1.0);
  tree.Set(17, 2.0);
  tree.Set(39, 1.0);
  EXPECT_EQ(tree.Find(0.0), 3u);
  EXPECT_EQ(tree.Find(0.999), 3u);
  EXPECT_EQ(tree.Find(1.0), 17u);
  EXPECT_EQ(tree.Find(2.999), 17u);
  EXPECT_EQ(tree.Find(3.5), 39u);
  EXPECT_EQ(tree.Find(4.0), 39u);  // mass == Total: clamped to the last positive slot
  EXPECT_EQ(tree.Find(100.0), 39u);
  EXPECT_EQ(tree.Find(-1.0), 3u);
  tree.Set(39, 0.0);
  EXPECT_EQ(tree.Find(3.5), 17u);  // never a zero-weight slot
}

TEST(SumTreeTest, RejectsBadInput) {
  SumTree tree(8);
  EXPECT_THROW(tree.Set(8, 1.0), Error);
  EXPECT_THROW(tree.Set(0, -1.0), Error);
  EXPECT_THROW(tree.Set(0, std::nan("")), Error);
  EXPECT_THROW(SumTree(0), Error);
  EXPECT_THROW(tree.Find(0.5), Error);  // empty tree
}

TEST(SumTreeTest, ClearEmpties) {
  SumTree tree(100);
  for (size_t i = 0; i < 100; ++i) tree.Set(i, 1.0);
  EXPECT_DOUBLE_EQ(tree.Total(), 100.0);
  tree.Clear();
  EXPECT_DOUBLE_EQ(tree.Total(), 0.0);
}

}  // namespace
}  // namespace apprentice::replay
