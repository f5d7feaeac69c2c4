// Files that must survive crashes and never be loaded damaged (checkpoints, policy snapshots):
//   magic (8 bytes) · format version u32 · payload size u64 · payload · FNV-1a 64 of payload u64
// Written atomically: "<path>.tmp.<pid>" is written, fsync'ed and renamed over path, then the
// directory is fsync'ed, so a crash leaves the old file or the new one, never a torn one.
#pragma once

#include <cstdint>
#include <cstring>
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

namespace apprentice {

// Writes the concatenation of parts to path atomically: "<path>.tmp.<pid>" is written, fsync'ed
// and renamed over path, then the directory is fsync'ed; the parent directory is created when
// missing. Every on-disk format of the project (checkpoints, snapshots) writes through this.
// Throws Error(kIo) naming the file.
void WriteFileAtomically(const std::string& path, std::initializer_list<std::string_view> parts);

// Throws Error(kIo) when the file cannot be written. magic must have 8 characters.
void WriteChecksummedFile(const std::string& path, std::string_view magic, uint32_t version,
                          std::string_view payload);

// The payload. Throws Error(kIo) when the file cannot be opened, Error(kCorrupt) naming the
// file when the magic, version, length or checksum is wrong.
std::string ReadChecksummedFile(const std::string& path, std::string_view magic, uint32_t version);

// Append-only journals (incremental checkpoints): a file of records, each framed as
//   magic (8 bytes) · format version u32 · payload size u64 · payload · FNV-1a 64 of payload u64.
// AppendChecksummedRecord appends one record and fsyncs the file (and, when it created the file,
// its directory); it returns the file's size after the record. A crash may leave a torn record at
// the end: readers take only the first `valid_bytes` (what a manifest recorded after the append).
// Throws Error(kIo) naming the file.
uint64_t AppendChecksummedRecord(const std::string& path, std::string_view magic, uint32_t version,
                                 std::string_view payload);
// The payloads of the records in the first valid_bytes of path. Error(kIo) when the file cannot be
// opened, Error(kCorrupt) naming the file when it is shorter than valid_bytes or a record in that
// range is damaged.
std::vector<std::string> ReadChecksummedRecords(const std::string& path, std::string_view magic,
                                                uint32_t version, uint64_t valid_bytes);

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
