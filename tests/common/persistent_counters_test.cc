// Counters in a mapped file outlive a process killed with SIGKILL: its successor reads them.
#include "core/common/persistent_counters.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "core/common/error.h"
#include "tests/common/subprocess.h"

namespace apprentice {
namespace {

namespace fs = std::filesystem;

std::string TempPath(const char* name) {
  fs::path dir = fs::temp_directory_path() / apprentice::testing::UniqueRunId("counters");
  fs::create_directories(dir);
  return (dir / name).string();
}

TEST(PersistentCountersTest, ValuesOutliveAKilledProcess) {
  const std::string path = TempPath("actor-0.counters");
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    PersistentCounters c(path, "APRTEST1", 3);
    c.Set(0, 25372);
    c.Set(2, 7);
    ::raise(SIGKILL);  // no destructor, no flush: only the mapping's pages remain
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status));
  PersistentCounters again(path, "APRTEST1", 3);
  EXPECT_EQ(again.previous(0), 25372u);
  EXPECT_EQ(again.previous(1), 0u);
  EXPECT_EQ(again.previous(2), 7u);
  EXPECT_EQ(again.previous(3), 0u);  // beyond the slots
  fs::remove_all(fs::path(path).parent_path());
}

TEST(PersistentCountersTest, AFileOfAnotherKindOrSizeStartsAtZero) {
  const std::string path = TempPath("x.counters");
  {
    PersistentCounters c(path, "APRTEST1", 2);
    c.Set(0, 5);
  }
  EXPECT_EQ(PersistentCounters(path, "APRTEST2", 2).previous(0), 0u);  // other magic
  {
    PersistentCounters c(path, "APRTEST1", 2);
    c.Set(0, 5);
  }
  EXPECT_EQ(PersistentCounters(path, "APRTEST1", 4).previous(0), 0u);  // other size
  try {
    PersistentCounters bad("/nonexistent-dir/x.counters", "APRTEST1", 1);
    FAIL() << "opened a file in a missing directory";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kIo);
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir/x.counters"), std::string::npos);
  }
  fs::remove_all(fs::path(path).parent_path());
}

}  // namespace
}  // namespace apprentice
