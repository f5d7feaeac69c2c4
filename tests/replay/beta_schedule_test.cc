#include "replay_server/beta_schedule.h"

#include <gtest/gtest.h>

#include "core/common/error.h"

namespace apprentice::replay {
namespace {

TEST(BetaScheduleTest, AnnealsLinearlyToOne) {
  BetaSchedule beta(0.4, 1000);
  EXPECT_DOUBLE_EQ(beta(0), 0.4);
  EXPECT_DOUBLE_EQ(beta(500), 0.7);
  EXPECT_DOUBLE_EQ(beta(1000), 1.0);
  EXPECT_DOUBLE_EQ(beta(100000), 1.0);
  EXPECT_DOUBLE_EQ(BetaSchedule(0.4, 0)(0), 1.0);
  EXPECT_THROW(BetaSchedule(1.5, 10), Error);
}

}  // namespace
}  // namespace apprentice::replay
