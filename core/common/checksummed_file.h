// The checkpoint container: the one on-disk framing of every file that must survive crashes and
// never be loaded damaged (learner, replay and discriminator checkpoints, policy snapshots). The
// layout, byte by byte, the kinds and their sections are documented in docs/checkpoint-format.md.
//
// A frame is
//   "APCK" · kind tag (8 ASCII bytes) · kind format version u32 · section count u32 ·
//   sections size N u64 · N bytes of sections · FNV-1a 64 of the 28 + N bytes before it u64
// and a section is: name (u32 length + bytes) · type u8 · value (u64 length + bytes).
// A whole file holds one frame and is written atomically: "<path>.tmp.<pid>" is written,
// fsync'ed and renamed over path, then the directory is fsync'ed, so a crash leaves the old file
// or the new one, never a torn one. A journal (incremental replay checkpoints) is a file of
// frames appended one by one; a crash may tear the last one, which its manifest never counts.
#pragma once

#include <cstdint>
#include <cstring>
#include <initializer_list>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace apprentice {

// Writes the concatenation of parts to path atomically: "<path>.tmp.<pid>" is written, fsync'ed
// and renamed over path, then the directory is fsync'ed; the parent directory is created when
// missing. Throws Error(kIo) naming the file.
void WriteFileAtomically(const std::string& path, std::initializer_list<std::string_view> parts);

// What a file is: the tag in its header, the format version this build writes and reads, and a
// name for messages and tools.
struct FileKind {
  std::string_view tag;  // 8 ASCII characters
  uint32_t version = 0;
  std::string_view name;
  bool journal = false;  // a file of appended frames rather than one frame
};

namespace file_kinds {
inline constexpr FileKind kLearnerCheckpoint{"LEARNCKP", 2, "learner checkpoint"};
inline constexpr FileKind kReplayManifest{"RPLMANIF", 3, "replay manifest"};
inline constexpr FileKind kReplayDemos{"RPLDEMOS", 3, "replay demo rows"};
inline constexpr FileKind kReplayJournal{"RPLJRNAL", 3, "replay journal log", true};
inline constexpr FileKind kDiscriminatorCheckpoint{"DISCRCKP", 2, "discriminator checkpoint"};
inline constexpr FileKind kPolicySnapshot{"POLICYSN", 2, "policy snapshot"};
}  // namespace file_kinds

// Every kind of this build; nullptr for an unknown tag.
const FileKind* FindFileKind(std::string_view tag);
// The kind a file of the format before the container began with (its 8-byte magic), or nullptr.
const FileKind* FindLegacyMagic(std::string_view magic);

// A file of the format before the container: 8-byte magic · u32 version · (learner checkpoints
// only: u32 record count ·) u64 payload size N · payload · FNV-1a 64 of the payload. Policy
// snapshots of that format (version 1) are still read; the other kinds name it on reading.
struct LegacyFrame {
  bool ok = false;
  std::string problem;  // when not ok: "truncated", "checksum mismatch", ...
  std::string magic;
  uint32_t version = 0;
  std::string_view payload;  // into the bytes parsed
};
LegacyFrame ParseLegacyFrame(std::string_view bytes);

inline constexpr std::string_view kContainerMagic = "APCK";
inline constexpr size_t kFrameHeaderSize = 4 + 8 + 4 + 4 + 8;
inline constexpr size_t kFrameTrailerSize = 8;

enum class SectionType : uint8_t { kU64 = 1, kF64 = 2, kString = 3, kFloats = 4, kBytes = 5 };
// "u64", "f64", "string", "f32[]", "bytes"; "type N" for an unknown one.
std::string SectionTypeName(uint8_t type);

struct Section {
  std::string name;
  uint8_t type = 0;
  std::string value;
};

// One frame parsed from the start of some bytes, whatever its kind: what readers check and what
// tools report. state is ok, or names the first thing that is wrong.
struct ParsedFrame {
  enum class State { kOk, kNotContainer, kTruncated, kMismatch, kBadSections };
  State state = State::kOk;
  std::string problem;  // for every state but kOk: what is wrong, for messages
  std::string tag;
  uint32_t version = 0;
  uint32_t section_count = 0;
  uint64_t frame_bytes = 0;  // header + sections + checksum, when the header could be read
  std::vector<Section> sections;
};
ParsedFrame ParseFrame(std::string_view bytes);
// "ok", "not a container", "truncated", "mismatch", "bad sections".
std::string_view StateName(ParsedFrame::State state);

// A frame around sections already encoded (what SectionWriter::Frame writes; for tests).
std::string EncodeFrame(const FileKind& kind, uint32_t section_count, std::string_view sections);

// Builds the sections of one frame.
class SectionWriter {
 public:
  void PutU64(std::string_view name, uint64_t value);
  void PutF64(std::string_view name, double value);
  void PutString(std::string_view name, std::string_view value);
  void PutFloats(std::string_view name, std::span<const float> values);
  void PutBytes(std::string_view name, std::string_view value);
  void Put(std::string_view name, SectionType type, std::string_view value);
  uint32_t count() const { return count_; }

  // The whole frame: header, sections, checksum.
  std::string Frame(const FileKind& kind) const;
  // Writes the frame atomically as the whole file at path (creating its directory). Error(kIo).
  void WriteTo(const std::string& path, const FileKind& kind) const;
  // Appends the frame to the journal at path and fsyncs it (and, when it created the file, its
  // directory); returns the file's size after the frame. Error(kIo) naming the file.
  uint64_t AppendTo(const std::string& path, const FileKind& kind) const;

 private:
  std::string body_;
  uint32_t count_ = 0;
};

// The verified sections of one frame. Every error is Error(kCorrupt) naming the file (and the
// frame's byte offset in a journal) and what is wrong; Error(kIo) when it cannot be read.
class SectionReader {
 public:
  // The single frame of a whole file of `kind`: wrong magic or kind, another format version
  // (an older build's file names its format), a truncated, padded or damaged file are corrupt.
  static SectionReader ReadFile(const std::string& path, const FileKind& kind);
  // The frames in the first valid_bytes of the journal at path (what its manifest recorded).
  // The same for a file already read (source names it in messages).
  static SectionReader Parse(std::string_view bytes, const std::string& source,
                             const FileKind& kind);
  static std::vector<SectionReader> ReadRecords(const std::string& path, const FileKind& kind,
                                                uint64_t valid_bytes);

  bool Has(std::string_view name) const { return index_.count(name) != 0; }
  // The value of a section of that type; a missing one or one of another type is corrupt.
  uint64_t GetU64(std::string_view name) const;
  double GetF64(std::string_view name) const;
  std::string GetString(std::string_view name) const;
  std::vector<float> GetFloats(std::string_view name) const;
  const std::string& GetBytes(std::string_view name) const;
  const std::vector<Section>& sections() const { return sections_; }
  // The file (and frame) for messages.
  const std::string& source() const { return source_; }

 private:
  SectionReader(std::string source, const FileKind& kind, std::vector<Section> sections);
  const std::string& Find(std::string_view name, SectionType type) const;
  const std::string& FindScalar(std::string_view name, SectionType type) const;  // 8 bytes
  std::string source_;
  std::string kind_name_;
  std::vector<Section> sections_;
  std::map<std::string, size_t, std::less<>> index_;
};

// A whole file as bytes; Error(kIo) naming it when it cannot be read.
std::string ReadWholeFile(const std::string& path);

// Appends/reads little-endian scalars and length-prefixed blobs to/from a payload.
class PayloadWriter {
 public:
  template <typename T>
  void Put(const T& v) {
    out_.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  void PutBytes(std::string_view bytes);  // u64 length + bytes
  template <typename T>
  void PutVector(const T& vec) {
    Put<uint64_t>(vec.size());
    out_.append(reinterpret_cast<const char*>(vec.data()), vec.size() * sizeof(vec[0]));
  }
  const std::string& str() const { return out_; }

 private:
  std::string out_;
};

// Every read is bounds-checked: reading past the end throws Error(kCorrupt) naming `source`.
class PayloadReader {
 public:
  PayloadReader(std::string_view payload, std::string source)
      : in_(payload), source_(std::move(source)) {}
  template <typename T>
  T Get() {
    T v;
    Need(sizeof v);
    std::memcpy(&v, in_.data() + pos_, sizeof v);
    pos_ += sizeof v;
    return v;
  }
  std::string GetBytes();
  template <typename T>
  void GetVector(T& vec) {
    const uint64_t n = Get<uint64_t>();
    if (n > (in_.size() - pos_) / sizeof(vec[0])) Fail("vector length beyond the end");
    vec.resize(n);
    if (n == 0) return;  // memcpy's pointers must be valid even for 0 bytes; data() may be null
    std::memcpy(vec.data(), in_.data() + pos_, n * sizeof(vec[0]));
    pos_ += n * sizeof(vec[0]);
  }
  bool done() const { return pos_ == in_.size(); }
  // Bytes not read yet: the bound for counts read from the payload before allocating by them.
  size_t remaining() const { return in_.size() - pos_; }

 private:
  void Need(size_t n) {
    if (in_.size() - pos_ < n) Fail("truncated payload");
  }
  [[noreturn]] void Fail(const char* what) const;
  std::string_view in_;
  size_t pos_ = 0;
  std::string source_;
};

}  // namespace apprentice
