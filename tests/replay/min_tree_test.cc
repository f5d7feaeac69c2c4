#include "replay_server/min_tree.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "core/common/error.h"

namespace apprentice::replay {
namespace {

TEST(MinTreeTest, SetRangeEqualsSetOnEachSlot) {
  const size_t n = 1000;
  MinTree ranged(n), single(n);
  std::mt19937_64 rng(6);
  std::uniform_real_distribution<float> u(0.1f, 5.0f);
  for (int round = 0; round < 300; ++round) {
    const size_t begin = rng() % n;
    const size_t end = std::min(n, begin + rng() % 70);
    const float value = round % 5 == 0 ? MinTree::kEmpty : u(rng);
    ranged.SetRange(begin, end, value);
    for (size_t s = begin; s < end; ++s) single.Set(s, value);
  }
  ASSERT_EQ(ranged.Min(), single.Min());
  for (int q = 0; q < 2000; ++q) {
    const size_t a = rng() % (n + 1), b = rng() % (n + 1);
    ASSERT_EQ(ranged.RangeMin(std::min(a, b), std::max(a, b)),
              single.RangeMin(std::min(a, b), std::max(a, b)));
  }
  EXPECT_THROW(ranged.SetRange(10, 1001, 1.0f), Error);
}

TEST(MinTreeTest, RangeMinMatchesBruteForce) {
  const size_t n = 777;
  MinTree tree(n);
  std::vector<float> v(n, MinTree::kEmpty);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<float> u(0.1f, 10.0f);
  for (int i = 0; i < 3000; ++i) {
    const size_t slot = rng() % n;
    v[slot] = i % 5 == 0 ? MinTree::kEmpty : u(rng);
    tree.Set(slot, v[slot]);
  }
  EXPECT_EQ(tree.Min(), *std::min_element(v.begin(), v.end()));
  for (int q = 0; q < 2000; ++q) {
    size_t a = rng() % (n + 1), b = rng() % (n + 1);
    if (a > b) std::swap(a, b);
    const float want = a == b ? MinTree::kEmpty : *std::min_element(v.begin() + a, v.begin() + b);
    ASSERT_EQ(tree.RangeMin(a, b), want) << a << ".." << b;
  }
}

TEST(MinTreeTest, EmptySlotsNeverWin) {
  MinTree tree(64);
  EXPECT_EQ(tree.Min(), MinTree::kEmpty);
  tree.Set(10, 3.0f);
  tree.Set(50, 2.0f);
  EXPECT_EQ(tree.Min(), 2.0f);
  tree.Set(50, MinTree::kEmpty);
  EXPECT_EQ(tree.Min(), 3.0f);
  EXPECT_EQ(tree.RangeMin(11, 64), MinTree::kEmpty);
  EXPECT_EQ(tree.RangeMin(0, 11), 3.0f);
}

}  // namespace
}  // namespace apprentice::replay
