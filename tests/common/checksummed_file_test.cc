#include "core/common/checksummed_file.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "core/common/error.h"
#include "tests/common/subprocess.h"

namespace apprentice {
namespace {

namespace fs = std::filesystem;

std::string TempPath(const char* name) {
  fs::path dir = fs::temp_directory_path() / apprentice::testing::UniqueRunId("ckfile");
  fs::create_directories(dir);
  return (dir / name).string();
}

ErrorCode CodeOf(const std::string& path) {
  try {
    ReadChecksummedFile(path, "APTEST01", 3);
  } catch (const Error& e) {
    return e.code();
  }
  return ErrorCode::kInternal;
}

TEST(ChecksummedFileTest, RoundTripAndEveryKindOfDamage) {
  const std::string path = TempPath("x.bin");
  PayloadWriter w;
  w.Put<uint64_t>(42);
  w.PutBytes("layout text");
  w.PutVector(std::vector<float>{1, 2, 3});
  WriteChecksummedFile(path, "APTEST01", 3, w.str());
  const std::string payload = ReadChecksummedFile(path, "APTEST01", 3);
  PayloadReader r(payload, path);
  EXPECT_EQ(r.Get<uint64_t>(), 42u);
  EXPECT_EQ(r.GetBytes(), "layout text");
  std::vector<float> v;
  r.GetVector(v);
  EXPECT_EQ(v, (std::vector<float>{1, 2, 3}));
  EXPECT_TRUE(r.done());
  EXPECT_THROW(r.Get<uint32_t>(), Error);  // past the end: corrupt, not undefined behaviour

  std::string bytes;
  {
    std::ifstream in(path, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  auto write = [&](const std::string& b) {
    std::ofstream(path, std::ios::binary | std::ios::trunc) << b;
  };
  std::string flipped = bytes;
  flipped[30] ^= 0x40;
  write(flipped);
  EXPECT_EQ(CodeOf(path), ErrorCode::kCorrupt);
  write(bytes.substr(0, bytes.size() - 5));
  EXPECT_EQ(CodeOf(path), ErrorCode::kCorrupt);
  write("APWRONG1" + bytes.substr(8));
  EXPECT_EQ(CodeOf(path), ErrorCode::kCorrupt);
  write(bytes);
  EXPECT_THROW(ReadChecksummedFile(path, "APTEST01", 4), Error);  // other format version
  EXPECT_EQ(CodeOf(path + ".missing"), ErrorCode::kIo);
  // No temporary file is left behind.
  int files = 0;
  for (auto& e : fs::directory_iterator(fs::path(path).parent_path())) files += e.is_regular_file();
  EXPECT_EQ(files, 1);
}

// Found by tests/fuzz/fuzz_replay_checkpoint.cc: a damaged manifest's valid length of 2^42 bytes
// was allocated before the file was read. It must be Error(kCorrupt) without the allocation.
TEST(ChecksummedFileTest, ValidLengthBeyondTheFileIsCorruptWithoutAllocatingIt) {
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("apprentice_journal_huge_" + std::to_string(::getpid())))
                               .string();
  AppendChecksummedRecord(path, "APTEST01", 3, "payload");
  try {
    ReadChecksummedRecords(path, "APTEST01", 3, uint64_t{1} << 42);
    ADD_FAILURE() << "a length beyond the file was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kCorrupt);
    EXPECT_NE(std::string(e.what()).find("shorter"), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
}

TEST(ChecksummedFileTest, JournalRecordsReadUpToTheValidLengthAndDamageNamesTheFile) {
  const std::string path = TempPath("journal.log");
  const uint64_t after_one = AppendChecksummedRecord(path, "APJRNL01", 1, "first");
  const uint64_t after_two = AppendChecksummedRecord(path, "APJRNL01", 1, std::string(1000, 'x'));
  EXPECT_GT(after_two, after_one);
  EXPECT_EQ(fs::file_size(path), after_two);
  auto records = ReadChecksummedRecords(path, "APJRNL01", 1, after_two);
  ASSERT_EQ(records.size(), 2u);
  EXPECT_EQ(records[0], "first");
  EXPECT_EQ(records[1], std::string(1000, 'x'));
  // What a manifest recorded after the first append: the second record is not read.
  EXPECT_EQ(ReadChecksummedRecords(path, "APJRNL01", 1, after_one).size(), 1u);
  // A torn tail beyond the valid length is ignored.
  { std::ofstream(path, std::ios::app | std::ios::binary) << "torn"; }
  EXPECT_EQ(ReadChecksummedRecords(path, "APJRNL01", 1, after_two).size(), 2u);
  // A flipped byte inside the valid part, a valid length beyond the file, a wrong magic.
  {
    std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(after_one + 30));
    f.write("!", 1);
  }
  for (const auto& [valid, magic] :
       {std::pair{after_two, "APJRNL01"}, std::pair{after_two + 100, "APJRNL01"},
        std::pair{after_one, "APJRNL02"}}) {
    try {
      ReadChecksummedRecords(path, magic, 1, valid);
      FAIL() << "read a damaged journal (" << valid << ", " << magic << ")";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::kCorrupt);
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace apprentice
