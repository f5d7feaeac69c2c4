// SideThread runs one job at a time beside the caller, and hands back what the job threw.
#include "core/common/side_thread.h"

#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <thread>

namespace apprentice {
namespace {

TEST(SideThreadTest, RunsEachJobOnAnotherThreadWhileTheCallerWorks) {
  SideThread side;
  side.Wait();  // nothing started: returns at once
  const auto caller = std::this_thread::get_id();
  for (int round = 0; round < 100; ++round) {
    std::thread::id worker;
    long side_sum = 0, own_sum = 0;
    side.Start([&] {
      worker = std::this_thread::get_id();
      for (int i = 0; i <= round; ++i) side_sum += i;
    });
    for (int i = 0; i <= round; ++i) own_sum += i;
    side.Wait();
    EXPECT_NE(worker, caller);
    EXPECT_EQ(side_sum, own_sum);
  }
}

TEST(SideThreadTest, WaitRethrowsWhatTheJobThrewAndTheThreadGoesOn) {
  SideThread side;
  side.Start([] { throw std::runtime_error("job failed"); });
  EXPECT_THROW(side.Wait(), std::runtime_error);
  side.Wait();  // the error was handed over once
  std::atomic<bool> ran{false};
  side.Start([&] { ran = true; });
  side.Wait();
  EXPECT_TRUE(ran);
}

}  // namespace
}  // namespace apprentice
