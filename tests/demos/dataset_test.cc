#include "core/demos/dataset.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/common/error.h"

namespace apprentice::demos {
namespace {

DemoDataset MakeDataset() {
  DemoDataset d;
  d.obs_dim = 2;
  d.act_dim = 1;
  // Episode 0: rows 0-2 terminated; episode 1: rows 3-4 timeout; episode 2: row 5, open.
  const uint8_t term[] = {0, 0, 1, 0, 0, 0};
  const uint8_t tout[] = {0, 0, 0, 0, 1, 0};
  for (int i = 0; i < 6; ++i) {
    d.observations.insert(d.observations.end(), {float(i), float(-i)});
    d.next_observations.insert(d.next_observations.end(), {float(i + 1), float(-i - 1)});
    d.actions.push_back(0.1f * i);
    d.rewards.push_back(1.0f);
    d.dense_rewards.push_back(float(i));
    d.terminals.push_back(term[i]);
    d.timeouts.push_back(tout[i]);
  }
  return d;
}

TEST(DemoDatasetTest, EpisodesFollowTerminalsAndTimeouts) {
  const auto episodes = MakeDataset().Episodes();
  ASSERT_EQ(episodes.size(), 3u);
  EXPECT_EQ(episodes[0].begin, 0u);
  EXPECT_EQ(episodes[0].end, 3u);
  EXPECT_TRUE(episodes[0].terminated);
  EXPECT_FALSE(episodes[0].truncated);
  EXPECT_EQ(episodes[1].begin, 3u);
  EXPECT_EQ(episodes[1].end, 5u);
  EXPECT_TRUE(episodes[1].truncated);
  EXPECT_EQ(episodes[2].length(), 1u);
  EXPECT_TRUE(episodes[2].truncated);  // the data ends inside the episode: bootstrap
}

TEST(DemoDatasetTest, FirstEpisodesKeepsTheirRowsAndReturns) {
  DemoDataset d = MakeDataset();
  d.episode_returns = d.ComputeEpisodeReturns();
  const DemoDataset two = FirstEpisodes(d, 2);
  ASSERT_EQ(two.Episodes().size(), 2u);
  EXPECT_EQ(two.size(), 5u);  // rows 0-4
  EXPECT_EQ(two.observations.size(), 10u);
  EXPECT_EQ(two.next_observations.back(), -5.0f);
  EXPECT_EQ(two.actions.back(), 0.4f);
  ASSERT_EQ(two.episode_returns.size(), 2u);
  EXPECT_EQ(two.episode_returns[1], d.episode_returns[1]);
  EXPECT_NO_THROW(Validate(two, "first-two"));
  EXPECT_EQ(FirstEpisodes(d, 1).size(), 3u);
  EXPECT_EQ(FirstEpisodes(d, 0).size(), 6u);  // 0: all
  EXPECT_EQ(FirstEpisodes(d, 9).size(), 6u);  // more than there are: all
}

TEST(DemoDatasetTest, BothFlagsMeanTerminated) {
  DemoDataset d = MakeDataset();
  d.timeouts[2] = 1;
  const auto episodes = d.Episodes();
  EXPECT_TRUE(episodes[0].terminated);
  EXPECT_FALSE(episodes[0].truncated);
}

TEST(DemoDatasetTest, ReturnsUseDenseRewards) {
  const auto returns = MakeDataset().ComputeEpisodeReturns();
  ASSERT_EQ(returns.size(), 3u);
  EXPECT_DOUBLE_EQ(returns[0], 0 + 1 + 2);
  EXPECT_DOUBLE_EQ(returns[1], 3 + 4);
  EXPECT_DOUBLE_EQ(returns[2], 5);
}

void ExpectFieldError(const DemoDataset& d, const std::string& field) {
  try {
    Validate(d, "mem.h5");
    FAIL() << "expected an error on " << field;
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kDataFile);
    EXPECT_NE(std::string(e.what()).find("mem.h5: field '" + field + "'"), std::string::npos)
        << e.what();
  }
}

TEST(DemoDatasetTest, ValidateNamesTheField) {
  EXPECT_NO_THROW(Validate(MakeDataset(), "mem.h5"));
  DemoDataset d = MakeDataset();
  d.actions.pop_back();
  ExpectFieldError(d, "actions");
  d = MakeDataset();
  d.next_observations[3] = std::nanf("");
  ExpectFieldError(d, "next_observations");
  d = MakeDataset();
  d.timeouts[1] = 3;
  ExpectFieldError(d, "timeouts");
  d = MakeDataset();
  d.dense_rewards.resize(2);
  ExpectFieldError(d, "dense_rewards");
}

}  // namespace
}  // namespace apprentice::demos
