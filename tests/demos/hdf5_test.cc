// Write/read round trip and every validation error of the HDF5 reader. Bad files are crafted with
// the HDF5 C API directly, the way a foreign tool (h5py, D4RL) would have written them.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "core/common/error.h"
#include "core/demos/reader.h"
#include "core/demos/writer.h"
#include "tests/common/log_capture.h"

namespace apprentice::demos {
namespace {

namespace fs = std::filesystem;

class DemosHdf5Test : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("apprentice_demos_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }

  fs::path dir_;
};

DemoDataset MakeDataset(int rows = 7) {
  DemoDataset d;
  d.task = "InvertedPendulum";
  d.source = "unit-test";
  d.obs_dim = 4;
  d.act_dim = 1;
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < 4; ++j) {
      d.observations.push_back(0.01f * i + j);
      d.next_observations.push_back(0.01f * (i + 1) + j);
    }
    d.actions.push_back(-0.5f + 0.1f * i);
    d.rewards.push_back(i == 3 ? 1.0f : 0.0f);
    d.dense_rewards.push_back(1.0f);
    d.terminals.push_back(i == 3 ? 1 : 0);
    d.timeouts.push_back(i == rows - 1 ? 1 : 0);
  }
  return d;
}

// Raw HDF5 helpers for crafting foreign or broken files.
void RawFloat(hid_t f, const char* name, hid_t file_type, hid_t mem_type, const void* data,
              std::vector<hsize_t> dims) {
  hid_t space = H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr);
  hid_t d = H5Dcreate2(f, name, file_type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  ASSERT_GE(d, 0);
  ASSERT_GE(H5Dwrite(d, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), 0);
  H5Dclose(d);
  H5Sclose(space);
}

void Replace(const std::string& path, const char* name, hid_t file_type, hid_t mem_type,
             const void* data, std::vector<hsize_t> dims) {
  hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  if (H5Lexists(f, name, H5P_DEFAULT) > 0) H5Ldelete(f, name, H5P_DEFAULT);
  if (data != nullptr) RawFloat(f, name, file_type, mem_type, data, dims);
  H5Fclose(f);
}

void ExpectReadError(const std::string& path, const std::string& field, const std::string& detail,
                     const ReadOptions& options = {}) {
  try {
    ReadDataset(path, options);
    FAIL() << "expected an error on field " << field;
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.code(), ErrorCode::kDataFile) << what;
    EXPECT_NE(what.find(path + ": field '" + field + "'"), std::string::npos) << what;
    EXPECT_NE(what.find(detail), std::string::npos) << what;
  }
}

TEST_F(DemosHdf5Test, RoundTrip) {
  const DemoDataset d = MakeDataset();
  const std::string path = Path("rt.h5");
  WriteDataset(path, d);
  EXPECT_FALSE(fs::exists(path + ".tmp"));
  ReadOptions options;
  options.expected_obs_dim = 4;
  options.expected_act_dim = 1;
  const DemoDataset r = ReadDataset(path, options);
  EXPECT_EQ(r.task, d.task);
  EXPECT_EQ(r.source, d.source);
  EXPECT_EQ(r.obs_dim, 4);
  EXPECT_EQ(r.act_dim, 1);
  EXPECT_EQ(r.observations, d.observations);
  EXPECT_EQ(r.actions, d.actions);
  EXPECT_EQ(r.rewards, d.rewards);
  EXPECT_EQ(r.dense_rewards, d.dense_rewards);
  EXPECT_EQ(r.terminals, d.terminals);
  EXPECT_EQ(r.timeouts, d.timeouts);
  EXPECT_EQ(r.next_observations, d.next_observations);
  ASSERT_EQ(r.episode_returns.size(), 2u);
  EXPECT_DOUBLE_EQ(r.episode_returns[0], 4.0);  // dense returns: 4 and 3 steps of 1
  EXPECT_DOUBLE_EQ(r.episode_returns[1], 3.0);
  const auto episodes = r.Episodes();
  ASSERT_EQ(episodes.size(), 2u);
  EXPECT_TRUE(episodes[0].terminated);
  EXPECT_TRUE(episodes[1].truncated);
}

// The file holds no write times: the same dataset written a few seconds apart gives the same
// bytes (what lets tests/demos/demos_cli_test.sh compare two recordings with cmp).
TEST_F(DemosHdf5Test, SameDataGivesTheSameBytes) {
  const DemoDataset d = MakeDataset();
  auto bytes = [](const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  WriteDataset(Path("a.h5"), d);
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));  // HDF5 times are in seconds
  WriteDataset(Path("b.h5"), d);
  const std::string a = bytes(Path("a.h5"));
  EXPECT_FALSE(a.empty());
  EXPECT_TRUE(a == bytes(Path("b.h5")));
}

TEST_F(DemosHdf5Test, DenseRewardsAreOptional) {
  DemoDataset d = MakeDataset();
  d.dense_rewards.clear();
  const std::string path = Path("nodense.h5");
  WriteDataset(path, d);
  const DemoDataset r = ReadDataset(path);
  EXPECT_TRUE(r.dense_rewards.empty());
  EXPECT_DOUBLE_EQ(r.episode_returns[0], 1.0);  // from the sparse rewards
}

TEST_F(DemosHdf5Test, WriterRefusesInvalidData) {
  DemoDataset d = MakeDataset();
  d.actions[2] = std::nanf("");
  EXPECT_THROW(WriteDataset(Path("bad.h5"), d), Error);
  EXPECT_FALSE(fs::exists(Path("bad.h5")));
}

TEST_F(DemosHdf5Test, MissingField) {
  const std::string path = Path("missing.h5");
  WriteDataset(path, MakeDataset());
  Replace(path, "timeouts", 0, 0, nullptr, {});
  ExpectReadError(path, "timeouts", "missing");
}

TEST_F(DemosHdf5Test, WrongShape) {
  const std::string path = Path("shape.h5");
  WriteDataset(path, MakeDataset());
  std::vector<float> rewards(6, 0.0f);  // 6 rows where the file has 7
  Replace(path, "rewards", H5T_IEEE_F32LE, H5T_NATIVE_FLOAT, rewards.data(), {6});
  ExpectReadError(path, "rewards", "expected 7 rows");

  WriteDataset(path, MakeDataset());
  std::vector<float> next(7 * 3, 0.0f);  // 3 columns where observations have 4
  Replace(path, "next_observations", H5T_IEEE_F32LE, H5T_NATIVE_FLOAT, next.data(), {7, 3});
  ExpectReadError(path, "next_observations", "expected 4 columns");

  WriteDataset(path, MakeDataset());
  std::vector<float> obs(7 * 4, 0.0f);
  Replace(path, "observations", H5T_IEEE_F32LE, H5T_NATIVE_FLOAT, obs.data(), {7 * 4});
  ExpectReadError(path, "observations", "expected 2 dimensions");
}

TEST_F(DemosHdf5Test, NonFiniteValue) {
  const std::string path = Path("nan.h5");
  DemoDataset d = MakeDataset();
  WriteDataset(path, d);
  std::vector<float> obs = d.observations;
  obs[2 * 4 + 1] = std::nanf("");
  Replace(path, "observations", H5T_IEEE_F32LE, H5T_NATIVE_FLOAT, obs.data(), {7, 4});
  ExpectReadError(path, "observations", "at row 2, column 1");

  WriteDataset(path, d);
  std::vector<double> rewards(7, 0.0);
  rewards[5] = 1e300;  // finite as float64, not representable as float32
  Replace(path, "rewards", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, rewards.data(), {7});
  ExpectReadError(path, "rewards", "non-finite");
}

// Overwrites a dataset's values in place, leaving its checksum attribute as it was. mem_type 0:
// the data is in the dataset's own type.
void Overwrite(const std::string& path, const char* name, hid_t mem_type, const void* data) {
  hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  hid_t d = H5Dopen2(f, name, H5P_DEFAULT);
  ASSERT_GE(d, 0);
  hid_t type = mem_type != 0 ? H5Tcopy(mem_type) : H5Dget_type(d);
  ASSERT_GE(H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), 0);
  H5Tclose(type);
  H5Dclose(d);
  H5Fclose(f);
}

using apprentice::testing::LogCapture;

TEST_F(DemosHdf5Test, EveryDatasetCarriesAChecksum) {
  const std::string path = Path("sums.h5");
  WriteDataset(path, MakeDataset());
  hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  for (const char* name : {"observations", "actions", "rewards", "dense_rewards", "terminals",
                           "timeouts", "next_observations"}) {
    hid_t d = H5Dopen2(f, name, H5P_DEFAULT);
    ASSERT_GE(d, 0) << name;
    EXPECT_GT(H5Aexists(d, "checksum_fnv1a64"), 0) << name;
    H5Dclose(d);
  }
  H5Fclose(f);
  LogCapture log;
  ReadDataset(path);
  EXPECT_EQ(log.text().find("checksum"), std::string::npos) << log.text();
}

TEST_F(DemosHdf5Test, FlippedRewardFailsTheChecksum) {
  const std::string path = Path("flip.h5");
  DemoDataset d = MakeDataset();
  WriteDataset(path, d);
  std::vector<float> rewards = d.rewards;
  rewards[4] = 0.5f;  // still a plausible value: only the checksum can tell
  Overwrite(path, "rewards", H5T_NATIVE_FLOAT, rewards.data());
  ExpectReadError(path, "rewards", "checksum mismatch");

  WriteDataset(path, d);
  std::vector<uint8_t> terminals = d.terminals;
  terminals[3] = 0;
  Overwrite(path, "terminals", 0, terminals.data());
  ExpectReadError(path, "terminals", "checksum mismatch");
}

TEST_F(DemosHdf5Test, FileWithoutChecksumsLoadsWithOneWarning) {
  const std::string path = Path("old.h5");
  const DemoDataset d = MakeDataset();
  WriteDataset(path, d);
  hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  for (const char* name : {"observations", "actions", "rewards", "dense_rewards", "terminals",
                           "timeouts", "next_observations"}) {
    hid_t ds = H5Dopen2(f, name, H5P_DEFAULT);
    ASSERT_GE(ds, 0) << name;
    ASSERT_GE(H5Adelete(ds, "checksum_fnv1a64"), 0) << name;
    H5Dclose(ds);
  }
  H5Fclose(f);
  LogCapture log;
  const DemoDataset r = ReadDataset(path);
  EXPECT_EQ(r.rewards, d.rewards);
  const std::string text = log.text();
  EXPECT_NE(text.find(path + ": no checksum"), std::string::npos) << text;
  EXPECT_NE(text.find("rewards"), std::string::npos) << text;
  EXPECT_EQ(text.find("no checksum"), text.rfind("no checksum")) << "one warning: " << text;
}

TEST_F(DemosHdf5Test, ValueBeyondTheBound) {
  const std::string path = Path("big.h5");
  DemoDataset d = MakeDataset();
  d.rewards[5] = 2e6f;
  EXPECT_THROW(WriteDataset(path, d), Error);  // the writer validates as well

  WriteDataset(path, MakeDataset());
  std::vector<float> rewards = MakeDataset().rewards;
  rewards[5] = -3e6f;
  Replace(path, "rewards", H5T_IEEE_F32LE, H5T_NATIVE_FLOAT, rewards.data(), {7});
  ExpectReadError(path, "rewards", "at row 5, column 0 (index 5) is beyond the bound");

  WriteDataset(path, MakeDataset());
  std::vector<float> rewards_inf = MakeDataset().rewards;
  rewards_inf[6] = std::numeric_limits<float>::infinity();
  Replace(path, "rewards", H5T_IEEE_F32LE, H5T_NATIVE_FLOAT, rewards_inf.data(), {7});
  ExpectReadError(path, "rewards", "non-finite value inf at row 6");
}

TEST_F(DemosHdf5Test, WrongDtype) {
  const std::string path = Path("dtype.h5");
  WriteDataset(path, MakeDataset());
  std::vector<int32_t> actions(7, 0);
  Replace(path, "actions", H5T_STD_I32LE, H5T_NATIVE_INT32, actions.data(), {7, 1});
  ExpectReadError(path, "actions", "dtype int32");

  WriteDataset(path, MakeDataset());
  std::vector<float> terminals(7, 0.0f);
  Replace(path, "terminals", H5T_IEEE_F32LE, H5T_NATIVE_FLOAT, terminals.data(), {7});
  ExpectReadError(path, "terminals", "dtype float32");

  WriteDataset(path, MakeDataset());
  std::vector<uint8_t> timeouts(7, 0);
  timeouts[4] = 2;
  Replace(path, "timeouts", H5T_STD_U8LE, H5T_NATIVE_UINT8, timeouts.data(), {7});
  ExpectReadError(path, "timeouts", "value 2 at row 4");
}

TEST_F(DemosHdf5Test, DimsMismatchNamesTask) {
  const std::string path = Path("dims.h5");
  WriteDataset(path, MakeDataset());
  ReadOptions options;
  options.expected_obs_dim = 11;
  options.task_name = "Hopper";
  ExpectReadError(path, "observations", "does not fit Hopper", options);
  options.expected_obs_dim = 4;
  options.expected_act_dim = 3;
  ExpectReadError(path, "actions", "act_dim 1 does not fit Hopper", options);
}

TEST_F(DemosHdf5Test, AttributeDisagreeingWithShape) {
  const std::string path = Path("attr.h5");
  WriteDataset(path, MakeDataset());
  hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  hid_t a = H5Aopen(f, "obs_dim", H5P_DEFAULT);
  int64_t wrong = 5;
  H5Awrite(a, H5T_NATIVE_INT64, &wrong);
  H5Aclose(a);
  H5Fclose(f);
  ExpectReadError(path, "obs_dim", "attribute says 5");
}

TEST_F(DemosHdf5Test, NotAnHdf5File) {
  const std::string path = Path("junk.h5");
  FILE* f = std::fopen(path.c_str(), "w");
  std::fputs("not hdf5", f);
  std::fclose(f);
  try {
    ReadDataset(path);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kDataFile);
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos);
  }
}

// A file as D4RL's h5py scripts write it: float64 arrays, (N, 1) rewards, numpy-bool flags
// (an int8 enum), no attributes, no next_observations, extra groups.
TEST_F(DemosHdf5Test, ForeignD4rlStyleFileLoads) {
  const std::string path = Path("d4rl.h5");
  const hsize_t n = 6;
  hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  std::vector<double> obs, act, rew;
  for (hsize_t i = 0; i < n; ++i) {
    for (int j = 0; j < 3; ++j) obs.push_back(10.0 * i + j);
    for (int j = 0; j < 2; ++j) act.push_back(0.5 * j);
    rew.push_back(static_cast<double>(i));
  }
  RawFloat(f, "observations", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, obs.data(), {n, 3});
  RawFloat(f, "actions", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, act.data(), {n, 2});
  RawFloat(f, "rewards", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, rew.data(), {n, 1});
  hid_t boolean = H5Tenum_create(H5T_NATIVE_INT8);
  int8_t v = 0;
  H5Tenum_insert(boolean, "FALSE", &v);
  v = 1;
  H5Tenum_insert(boolean, "TRUE", &v);
  // Episode A: rows 0-2 terminated. Episode B: rows 3-4, timeout at 4. Row 5: open end.
  const int8_t term[] = {0, 0, 1, 0, 0, 0};
  const int8_t tout[] = {0, 0, 0, 0, 1, 0};
  RawFloat(f, "terminals", boolean, boolean, term, {n});
  RawFloat(f, "timeouts", boolean, boolean, tout, {n});
  H5Tclose(boolean);
  hid_t g = H5Gcreate2(f, "infos", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  H5Gclose(g);
  H5Fclose(f);

  ReadOptions options;
  options.expected_obs_dim = 3;
  options.expected_act_dim = 2;
  const DemoDataset d = ReadDataset(path, options);
  EXPECT_EQ(d.obs_dim, 3);
  EXPECT_EQ(d.act_dim, 2);
  // Row 4 (timeout, no successor row in its episode) and row 5 (open end) are dropped; row 3
  // becomes the truncated end of episode B.
  ASSERT_EQ(d.size(), 4u);
  EXPECT_EQ(d.terminals, (std::vector<uint8_t>{0, 0, 1, 0}));
  EXPECT_EQ(d.timeouts, (std::vector<uint8_t>{0, 0, 0, 1}));
  EXPECT_FLOAT_EQ(d.next_observation(0)[0], 10.0f);  // row 1's observation
  EXPECT_FLOAT_EQ(d.next_observation(3)[0], 40.0f);  // row 4's observation
  EXPECT_FLOAT_EQ(d.rewards[3], 3.0f);
  EXPECT_EQ(d.Episodes().size(), 2u);
  EXPECT_EQ(d.task, "");
}

TEST_F(DemosHdf5Test, ForeignFileWithNextObservationsKeepsEveryRow) {
  const std::string path = Path("d4rl2.h5");
  DemoDataset d = MakeDataset();
  WriteDataset(path, d);
  // Strip the attributes and re-store flags as uint8, as some converters do.
  hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  for (const char* a : {"task", "source", "obs_dim", "act_dim", "episode_returns", "format"}) {
    H5Adelete(f, a);
  }
  H5Fclose(f);
  Replace(path, "terminals", H5T_STD_U8LE, H5T_NATIVE_UINT8, d.terminals.data(), {7});
  const DemoDataset r = ReadDataset(path);
  EXPECT_EQ(r.size(), 7u);
  EXPECT_EQ(r.terminals, d.terminals);
  EXPECT_EQ(r.episode_returns.size(), 2u);
}

}  // namespace
}  // namespace apprentice::demos
