#include "replay_server/checkpoint.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "core/common/error.h"
#include "tests/replay/test_util.h"

namespace apprentice::replay {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

class CheckpointTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("apprentice_ckpt_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
    path_ = (dir_ / "replay.ckpt").string();
  }
  void TearDown() override { fs::remove_all(dir_); }

  static TableOptions Options() {
    TableOptions o;
    o.obs_dim = 3;
    o.act_dim = 2;
    o.capacity = 64;
    o.max_chunk_steps = 16;
    o.beta_anneal_batches = 0;
    return o;
  }

  std::vector<TableState> MakeStates() {
    const auto demos = testing::MakeDemos(3, 2, 2, 5);
    table_ = std::make_unique<Table>(Options(), &demos);
    for (int c = 0; c < 9; ++c) {
      auto chunk = testing::MakeChunk(3, 2, 10, 10.0f * c, c % 2 == 0,
                                      {{4, step_flags::kTruncated}});
      chunk.episode_id = static_cast<uint64_t>(c / 2);
      table_->Insert(chunk.view(), 10ms);
    }
    const uint64_t keys[] = {3, 60, 70, 99};
    const float priorities[] = {0.1f, 5.0f, 2.0f, 0.5f};
    table_->UpdatePriorities(keys, priorities);
    TableOptions u = Options();
    u.name = "uniform";
    u.selector = "uniform";
    Table uniform(u);
    auto chunk = testing::MakeChunk(3, 2, 7, 0);
    uniform.Insert(chunk.view(), 10ms);
    return {table_->Checkpoint(), uniform.Checkpoint()};
  }

  void ExpectCorrupt(const std::string& detail) {
    try {
      ReadCheckpoint(path_);
      FAIL() << "a damaged checkpoint was loaded";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::kCorrupt) << e.what();
      EXPECT_NE(std::string(e.what()).find(path_), std::string::npos);
      EXPECT_NE(std::string(e.what()).find(detail), std::string::npos) << e.what();
    }
  }

  fs::path dir_;
  std::string path_;
  std::unique_ptr<Table> table_;
};

TEST_F(CheckpointTest, RoundTripRestoresEveryTable) {
  const auto states = MakeStates();
  WriteCheckpoint(path_, states);
  for (const auto& entry : fs::directory_iterator(dir_)) {
    EXPECT_EQ(entry.path().filename(), "replay.ckpt");  // no temporary left behind
  }
  const auto loaded = ReadCheckpoint(path_);
  ASSERT_EQ(loaded.size(), 2u);
  EXPECT_EQ(loaded[0].options.name, "prioritized");
  EXPECT_EQ(loaded[1].options.selector, "uniform");
  EXPECT_EQ(loaded[0].storage.observations, states[0].storage.observations);
  EXPECT_EQ(loaded[0].weights, states[0].weights);
  EXPECT_EQ(loaded[0].stats.total_inserts, states[0].stats.total_inserts);

  Table restored(Options());
  restored.Restore(loaded[0]);
  SampleBatch a, b;
  SampleSpec spec;
  spec.batch_size = 64;
  spec.sequence_length = 6;
  ASSERT_EQ(table_->Sample(spec, &a), Status::kOk);
  ASSERT_EQ(restored.Sample(spec, &b), Status::kOk);
  EXPECT_EQ(a.keys, b.keys);
  EXPECT_EQ(a.lengths, b.lengths);
  EXPECT_EQ(a.observations, b.observations);
  EXPECT_EQ(a.step_flags, b.step_flags);
  EXPECT_EQ(a.importance_weights, b.importance_weights);
  EXPECT_EQ(restored.Stats().demo_count, 10u);
}

TEST_F(CheckpointTest, FlippedByteIsDetected) {
  WriteCheckpoint(path_, MakeStates());
  const auto size = fs::file_size(path_);
  for (const size_t offset : {size_t{30}, size_t{size / 2}, size_t{size - 20}, size_t{size - 1}}) {
    WriteCheckpoint(path_, MakeStates());
    {
      std::fstream f(path_, std::ios::in | std::ios::out | std::ios::binary);
      f.seekg(static_cast<std::streamoff>(offset));
      char c = 0;
      f.read(&c, 1);
      c = static_cast<char>(c ^ 0x5a);
      f.seekp(static_cast<std::streamoff>(offset));
      f.write(&c, 1);
    }
    ExpectCorrupt("checksum mismatch");
  }
  // A flipped header byte: the magic or the size no longer fits.
  WriteCheckpoint(path_, MakeStates());
  {
    std::fstream f(path_, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(2);
    f.write("X", 1);
  }
  ExpectCorrupt("bad magic");
}

TEST_F(CheckpointTest, TruncationIsDetected) {
  WriteCheckpoint(path_, MakeStates());
  const auto size = fs::file_size(path_);
  fs::resize_file(path_, size - 1);
  ExpectCorrupt("truncated");
  fs::resize_file(path_, size / 3);
  ExpectCorrupt("truncated");
  fs::resize_file(path_, 10);
  ExpectCorrupt("truncated");
}

TEST_F(CheckpointTest, MissingFileIsAnIoError) {
  try {
    ReadCheckpoint(path_ + ".none");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kIo);
  }
}

TEST_F(CheckpointTest, RestoreRejectsMismatchedDims) {
  const auto states = MakeStates();
  TableOptions o = Options();
  o.obs_dim = 4;
  Table other(o);
  EXPECT_THROW(other.Restore(states[0]), Error);
}

}  // namespace
}  // namespace apprentice::replay
