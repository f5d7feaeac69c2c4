#include "replay_server/uniform_selector.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace apprentice::replay {
namespace {

// 10^6 draws over 100 present items (every third slot deleted): each count within 5σ of
// the binomial expectation.
TEST(UniformSelectorTest, FrequenciesAreUniformOverPresentSlots) {
  const size_t n = 150;
  UniformSelector sel(n);
  std::vector<bool> present(n, true);
  for (size_t i = 0; i < n; ++i) sel.Insert(i, 1.0 + i);  // priorities ignored
  for (size_t i = 0; i < n; i += 3) {
    sel.Delete(i);
    present[i] = false;
  }
  const double m = 100.0;
  EXPECT_DOUBLE_EQ(sel.Mass(0, n), m);
  const int draws = 1'000'000;
  std::vector<int> count(n, 0);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int d = 0; d < draws; ++d) ++count[sel.Sample(0, n, u(rng))];
  const double p = 1.0 / m;
  const double sigma = std::sqrt(draws * p * (1 - p));
  for (size_t i = 0; i < n; ++i) {
    if (!present[i]) {
      EXPECT_EQ(count[i], 0) << i;
    } else {
      EXPECT_NEAR(count[i], draws * p, 5 * sigma) << i;
    }
  }
}

TEST(UniformSelectorTest, RangesAndMinWeight) {
  UniformSelector sel(20);
  EXPECT_TRUE(std::isinf(sel.MinWeight(0, 20)));
  for (size_t i = 5; i < 15; ++i) sel.Insert(i, 0.0);
  EXPECT_DOUBLE_EQ(sel.Mass(0, 10), 5.0);
  EXPECT_DOUBLE_EQ(sel.MinWeight(0, 20), 1.0);
  EXPECT_EQ(sel.Sample(0, 20, 0.0), 5u);
  EXPECT_EQ(sel.Sample(0, 20, 0.999999), 14u);
  EXPECT_EQ(sel.Sample(10, 20, 0.0), 10u);
}

}  // namespace
}  // namespace apprentice::replay
