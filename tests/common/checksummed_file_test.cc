#include "core/common/checksummed_file.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "core/common/config.h"
#include "core/common/error.h"
#include "tests/common/subprocess.h"

namespace apprentice {
namespace {

namespace fs = std::filesystem;

constexpr FileKind kTest{"TESTKIND", 3, "test file"};
constexpr FileKind kJournal{"TESTJRNL", 1, "test journal", true};

std::string TempPath(const char* name) {
  fs::path dir = fs::temp_directory_path() / apprentice::testing::UniqueRunId("ckfile");
  fs::create_directories(dir);
  return (dir / name).string();
}

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

void WriteAll(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

// The message of the Error(kCorrupt) reading path as `kind` gives; "" when it reads.
std::string CorruptMessage(const std::string& path, const FileKind& kind = kTest) {
  try {
    SectionReader::ReadFile(path, kind);
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kCorrupt) << e.what();
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    return e.what();
  }
  return "";
}

SectionWriter Sample() {
  SectionWriter w;
  w.PutU64("count", 42);
  w.PutF64("rate", -1.5);
  w.PutString("layout", "layout text");
  w.PutFloats("values", std::vector<float>{1, 2, 3});
  w.PutBytes("blob", std::string("\0\1\2", 3));
  return w;
}

TEST(CheckpointContainerTest, SectionsRoundTrip) {
  const std::string path = TempPath("x.bin");
  Sample().WriteTo(path, kTest);
  const SectionReader r = SectionReader::ReadFile(path, kTest);
  EXPECT_EQ(r.GetU64("count"), 42u);
  EXPECT_EQ(r.GetF64("rate"), -1.5);
  EXPECT_EQ(r.GetString("layout"), "layout text");
  EXPECT_EQ(r.GetFloats("values"), (std::vector<float>{1, 2, 3}));
  EXPECT_EQ(r.GetBytes("blob"), std::string("\0\1\2", 3));
  ASSERT_EQ(r.sections().size(), 5u);
  EXPECT_EQ(r.sections()[3].name, "values");
  EXPECT_EQ(SectionTypeName(r.sections()[3].type), "f32[]");
  EXPECT_FALSE(r.Has("missing"));
  EXPECT_THROW(r.GetU64("missing"), Error);
  EXPECT_THROW(r.GetString("count"), Error);  // another type
  // The header: container magic, kind tag, version.
  const std::string bytes = ReadAll(path);
  EXPECT_EQ(bytes.substr(0, 12), "APCKTESTKIND");
  EXPECT_EQ(ParseFrame(bytes).version, 3u);
  EXPECT_EQ(ParseFrame(bytes).frame_bytes, bytes.size());
  // No temporary file is left behind.
  int files = 0;
  for (auto& e : fs::directory_iterator(fs::path(path).parent_path())) files += e.is_regular_file();
  EXPECT_EQ(files, 1);
}

TEST(CheckpointContainerTest, EveryKindOfDamageIsCorruptAndNamed) {
  const std::string path = TempPath("x.bin");
  Sample().WriteTo(path, kTest);
  const std::string good = ReadAll(path);
  // Every flipped byte, header included.
  for (size_t i = 0; i < good.size(); ++i) {
    std::string bad = good;
    bad[i] ^= 0x5a;
    WriteAll(path, bad);
    EXPECT_NE(CorruptMessage(path), "") << "byte " << i;
  }
  std::string flipped = good;
  flipped[kFrameHeaderSize + 3] ^= 0x40;
  WriteAll(path, flipped);
  EXPECT_NE(CorruptMessage(path).find("checksum mismatch"), std::string::npos);
  for (size_t keep : {size_t{0}, size_t{3}, size_t{20}, good.size() - 1}) {
    WriteAll(path, good.substr(0, keep));
    EXPECT_NE(CorruptMessage(path).find("truncated"), std::string::npos) << keep;
  }
  WriteAll(path, good + "x");
  EXPECT_NE(CorruptMessage(path).find("padded"), std::string::npos);
  WriteAll(path, "ZZZZ" + good.substr(4));
  EXPECT_NE(CorruptMessage(path).find("not a checkpoint container"), std::string::npos);
  WriteAll(path, good);
  EXPECT_NE(CorruptMessage(path, kJournal).find("wrong kind"), std::string::npos);
  const std::string newer = CorruptMessage(path, FileKind{"TESTKIND", 4, "test file"});
  EXPECT_NE(newer.find("format version 3, this build reads 4"), std::string::npos) << newer;
  try {
    SectionReader::ReadFile(path + ".missing", kTest);
    ADD_FAILURE() << "a missing file was read";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kIo);
  }
}

// A file of the format before the container (8-byte magic · u32 version · ...) names the format
// it has and the one this build reads.
TEST(CheckpointContainerTest, AnOlderFormatIsNamed) {
  const std::string path = TempPath("old.ckpt");
  std::string old = "APLRNCK1";
  const uint32_t version = 1;
  old.append(reinterpret_cast<const char*>(&version), sizeof version);
  old.append(40, '\0');
  WriteAll(path, old);
  const std::string what = CorruptMessage(path, file_kinds::kLearnerCheckpoint);
  EXPECT_NE(what.find("before the checkpoint container"), std::string::npos) << what;
  EXPECT_NE(what.find("APLRNCK1"), std::string::npos) << what;
  EXPECT_NE(what.find("learner checkpoint format 2"), std::string::npos) << what;
}

TEST(CheckpointContainerTest, OpaquePayloadsRoundTrip) {
  const std::string path = TempPath("p.bin");
  PayloadWriter w;
  w.Put<uint64_t>(42);
  w.PutBytes("layout text");
  w.PutVector(std::vector<float>{1, 2, 3});
  constexpr FileKind kTest{"TESTKIND", 3, "test file"};
  SectionWriter sections;
  sections.PutBytes("payload", w.str());
  sections.WriteTo(path, kTest);
  const std::string payload = SectionReader::ReadFile(path, kTest).GetBytes("payload");
  PayloadReader r(payload, path);
  EXPECT_EQ(r.Get<uint64_t>(), 42u);
  EXPECT_EQ(r.GetBytes(), "layout text");
  std::vector<float> v;
  r.GetVector(v);
  EXPECT_EQ(v, (std::vector<float>{1, 2, 3}));
  EXPECT_TRUE(r.done());
  EXPECT_THROW(r.Get<uint32_t>(), Error);  // past the end: corrupt, not undefined behaviour
  EXPECT_THROW(SectionReader::ReadFile(path, FileKind{"TESTKIND", 4, "test file"}),
               Error);  // other format version
}

// Found by tests/fuzz/fuzz_replay_checkpoint.cc: a damaged manifest's valid length of 2^42 bytes
// was allocated before the file was read. It must be Error(kCorrupt) without the allocation.
TEST(CheckpointContainerTest, ValidLengthBeyondTheFileIsCorruptWithoutAllocatingIt) {
  const std::string path = TempPath("huge.log");
  SectionWriter w;
  w.PutBytes("payload", "payload");
  w.AppendTo(path, kJournal);
  try {
    SectionReader::ReadRecords(path, kJournal, uint64_t{1} << 42);
    ADD_FAILURE() << "a length beyond the file was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kCorrupt);
    EXPECT_NE(std::string(e.what()).find("shorter"), std::string::npos) << e.what();
  }
}

TEST(CheckpointContainerTest, JournalFramesReadUpToTheValidLengthAndDamageNamesTheFile) {
  const std::string path = TempPath("journal.log");
  auto append = [&](const std::string& text) {
    SectionWriter w;
    w.PutBytes("payload", text);
    return w.AppendTo(path, kJournal);
  };
  const uint64_t after_one = append("first");
  const uint64_t after_two = append(std::string(1000, 'x'));
  EXPECT_GT(after_two, after_one);
  EXPECT_EQ(fs::file_size(path), after_two);
  auto records = SectionReader::ReadRecords(path, kJournal, after_two);
  ASSERT_EQ(records.size(), 2u);
  EXPECT_EQ(records[0].GetBytes("payload"), "first");
  EXPECT_EQ(records[1].GetBytes("payload"), std::string(1000, 'x'));
  // What a manifest recorded after the first append: the second frame is not read.
  EXPECT_EQ(SectionReader::ReadRecords(path, kJournal, after_one).size(), 1u);
  // A torn tail beyond the valid length is ignored.
  { std::ofstream(path, std::ios::app | std::ios::binary) << "torn"; }
  EXPECT_EQ(SectionReader::ReadRecords(path, kJournal, after_two).size(), 2u);
  // A flipped byte inside the valid part, a valid length beyond the file, a valid length inside
  // a frame, another kind.
  {
    std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(after_one + 40));
    f.write("!", 1);
  }
  const FileKind other{"OTHERJRN", 1, "other journal", true};
  for (const auto& [valid, kind] :
       {std::pair{after_two, kJournal}, std::pair{after_two + 100, kJournal},
        std::pair{after_one - 1, kJournal}, std::pair{after_one, other}}) {
    try {
      SectionReader::ReadRecords(path, kind, valid);
      FAIL() << "read a damaged journal (" << valid << ", " << kind.tag << ")";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::kCorrupt);
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace apprentice
