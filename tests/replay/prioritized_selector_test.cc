#include "replay_server/prioritized_selector.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <random>
#include <vector>

#include "core/common/error.h"

namespace apprentice::replay {
namespace {

// 10^6 draws over 200 items with priorities spanning 3 decades, α = 0.6. Tolerance: every
// item's frequency within 5 standard deviations of its binomial count (a false failure has
// probability < 1e-4 over all items), and the total variation distance below 0.01.
TEST(PrioritizedSelectorTest, FrequenciesMatchPriorities) {
  const size_t n = 200;
  const double alpha = 0.6;
  PrioritizedSelector sel(n, alpha);
  std::vector<double> w(n);
  double total = 0.0;
  for (size_t i = 0; i < n; ++i) {
    const double p = 0.01 * std::pow(1.035, static_cast<double>(i));  // 0.01 .. ~9.4
    sel.Insert(i, p);
    w[i] = std::pow(p, alpha);
    total += w[i];
  }
  const int draws = 1'000'000;
  std::vector<int> count(n, 0);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const auto start = std::chrono::steady_clock::now();
  for (int d = 0; d < draws; ++d) ++count[sel.Sample(0, n, u(rng))];
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  double tv = 0.0;
  for (size_t i = 0; i < n; ++i) {
    const double p = w[i] / total;
    const double sigma = std::sqrt(draws * p * (1 - p));
    EXPECT_NEAR(count[i], draws * p, 5 * sigma + 1) << "item " << i;
    tv += std::abs(count[i] / static_cast<double>(draws) - p);
  }
  EXPECT_LT(tv / 2, 0.01);
  std::printf("1e6 draws in %.3f s (%.0f ns/draw), total variation %.5f\n", seconds,
              seconds * 1e9 / draws, tv / 2);
}

TEST(PrioritizedSelectorTest, RangeSamplingStaysInRange) {
  PrioritizedSelector sel(100, 0.5);
  for (size_t i = 0; i < 100; ++i) sel.Insert(i, 1.0 + i);
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int d = 0; d < 10000; ++d) {
    const size_t s = sel.Sample(30, 37, u(rng));
    ASSERT_GE(s, 30u);
    ASSERT_LT(s, 37u);
  }
  EXPECT_NEAR(sel.Mass(30, 37), [&] {
    double m = 0;
    for (int i = 30; i < 37; ++i) m += std::pow(1.0 + i, 0.5);
    return m;
  }(), 1e-4);
  EXPECT_NEAR(sel.MinWeight(30, 37), std::sqrt(31.0), 1e-5);
}

TEST(PrioritizedSelectorTest, UpdateDeleteAndMin) {
  PrioritizedSelector sel(10, 1.0);
  sel.Insert(0, 4.0);
  sel.Insert(1, 2.0);
  EXPECT_DOUBLE_EQ(sel.MinWeight(0, 10), 2.0);
  sel.Update(1, 8.0);
  EXPECT_DOUBLE_EQ(sel.MinWeight(0, 10), 4.0);
  sel.Delete(0);
  EXPECT_DOUBLE_EQ(sel.MinWeight(0, 10), 8.0);
  EXPECT_DOUBLE_EQ(sel.Mass(0, 10), 8.0);
  EXPECT_EQ(sel.Weight(0), 0.0);
  // A zero priority still leaves the item sampleable (floored weight), never weight 0.
  sel.Insert(2, 0.0);
  EXPECT_GT(sel.Weight(2), 0.0);
  EXPECT_THROW(sel.Insert(3, -1.0), Error);
  EXPECT_THROW(sel.Insert(3, std::nan("")), Error);
  EXPECT_THROW(PrioritizedSelector(10, 1.5), Error);
}

TEST(PrioritizedSelectorTest, AlphaZeroIsUniform) {
  PrioritizedSelector sel(4, 0.0);
  sel.Insert(0, 100.0);
  sel.Insert(1, 0.001);
  EXPECT_DOUBLE_EQ(sel.Weight(0), sel.Weight(1));
}

}  // namespace
}  // namespace apprentice::replay
