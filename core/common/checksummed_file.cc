#include "core/common/checksummed_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/common/config.h"
#include "core/common/error.h"

namespace apprentice {
namespace {

[[noreturn]] void IoFail(const std::string& path, const std::string& what) {
  throw Error(ErrorCode::kIo, path + ": " + what + ": " + std::strerror(errno));
}

void WriteAll(int fd, const char* data, size_t size, const std::string& path) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      IoFail(path, "write failed");
    }
    data += n;
    size -= static_cast<size_t>(n);
  }
}

void SyncDirectoryOf(const std::string& path) {
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  const std::string dir = parent.empty() ? std::string(".") : parent.string();
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

}  // namespace

void WriteFileAtomically(const std::string& path, std::initializer_list<std::string_view> parts) {
  const std::filesystem::path target(path);
  if (target.has_parent_path()) {
    std::error_code ec;
    std::filesystem::create_directories(target.parent_path(), ec);
    if (ec) throw Error(ErrorCode::kIo, path + ": cannot create its directory: " + ec.message());
  }
  const std::string tmp = path + ".tmp." + std::to_string(getpid());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) IoFail(tmp, "cannot create");
  try {
    for (std::string_view part : parts) WriteAll(fd, part.data(), part.size(), tmp);
    if (::fsync(fd) != 0) IoFail(tmp, "fsync failed");
  } catch (...) {
    ::close(fd);
    ::unlink(tmp.c_str());
    throw;
  }
  if (::close(fd) != 0) {
    ::unlink(tmp.c_str());
    IoFail(tmp, "close failed");
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    ::unlink(tmp.c_str());
    IoFail(path, "rename failed");
  }
  SyncDirectoryOf(path);  // make the rename itself durable
}

namespace {

template <typename T>
void Append(std::string& out, const T& v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof v);
}

template <typename T>
T Load(std::string_view bytes, size_t at) {
  T v;
  std::memcpy(&v, bytes.data() + at, sizeof v);
  return v;
}

constexpr FileKind kKinds[] = {
    file_kinds::kLearnerCheckpoint,
    file_kinds::kReplayManifest,
    file_kinds::kReplayDemos,
    file_kinds::kReplayJournal,
    file_kinds::kDiscriminatorCheckpoint,
    file_kinds::kPolicySnapshot,
};

// The 8-byte magics that began each file before the container, with the kind they became.
struct Legacy {
  std::string_view magic;
  const FileKind* kind;
};
constexpr Legacy kLegacy[] = {
    {"APLRNCK1", &file_kinds::kLearnerCheckpoint},
    {"APRPLAY2", &file_kinds::kReplayManifest},
    {"APRDEMOS", &file_kinds::kReplayDemos},
    {"APRJRNL1", &file_kinds::kReplayJournal},
    {"APDISCK1", &file_kinds::kDiscriminatorCheckpoint},
    {"APPOLICY", &file_kinds::kPolicySnapshot},
    {"APPOFDC1", &file_kinds::kLearnerCheckpoint},
};

std::string Printable(std::string_view bytes) {
  std::string out;
  for (char c : bytes) out += (c >= 0x20 && c < 0x7f) ? c : '?';
  return out;
}

}  // namespace

const FileKind* FindFileKind(std::string_view tag) {
  for (const FileKind& k : kKinds)
    if (k.tag == tag) return &k;
  return nullptr;
}

const FileKind* FindLegacyMagic(std::string_view magic) {
  for (const Legacy& l : kLegacy)
    if (l.magic == magic) return l.kind;
  return nullptr;
}

std::string SectionTypeName(uint8_t type) {
  switch (static_cast<SectionType>(type)) {
    case SectionType::kU64:
      return "u64";
    case SectionType::kF64:
      return "f64";
    case SectionType::kString:
      return "string";
    case SectionType::kFloats:
      return "f32[]";
    case SectionType::kBytes:
      return "bytes";
  }
  return "type " + std::to_string(type);
}

std::string_view StateName(ParsedFrame::State state) {
  switch (state) {
    case ParsedFrame::State::kOk:
      return "ok";
    case ParsedFrame::State::kNotContainer:
      return "not a container";
    case ParsedFrame::State::kTruncated:
      return "truncated";
    case ParsedFrame::State::kMismatch:
      return "mismatch";
    case ParsedFrame::State::kBadSections:
      return "bad sections";
  }
  return "?";
}

ParsedFrame ParseFrame(std::string_view bytes) {
  ParsedFrame f;
  auto fail = [&](ParsedFrame::State state, std::string what) {
    f.state = state;
    f.problem = std::move(what);
    return f;
  };
  if (bytes.size() >= 4 && bytes.substr(0, 4) != kContainerMagic) {
    if (const FileKind* old = bytes.size() >= 12 ? FindLegacyMagic(bytes.substr(0, 8)) : nullptr) {
      f.tag = old->tag;
      f.version = Load<uint32_t>(bytes, 8);
      return fail(ParsedFrame::State::kNotContainer,
                  "written by the format before the checkpoint container (magic " +
                      std::string(bytes.substr(0, 8)) + ", " + std::string(old->name) + " format " +
                      std::to_string(f.version) + "); this build reads " + std::string(old->name) +
                      " format " + std::to_string(old->version) +
                      " in the checkpoint container: resume with the build that wrote it, or "
                      "start afresh");
    }
    return fail(ParsedFrame::State::kNotContainer,
                "not a checkpoint container (magic '" + Printable(bytes.substr(0, 4)) + "')");
  }
  if (bytes.size() < kFrameHeaderSize + kFrameTrailerSize) {
    return fail(ParsedFrame::State::kTruncated,
                "truncated: " + std::to_string(bytes.size()) + " bytes, shorter than a frame's " +
                    std::to_string(kFrameHeaderSize + kFrameTrailerSize) +
                    "-byte header and checksum");
  }
  f.tag = std::string(bytes.substr(4, 8));
  f.version = Load<uint32_t>(bytes, 12);
  f.section_count = Load<uint32_t>(bytes, 16);
  const uint64_t size = Load<uint64_t>(bytes, 20);
  const size_t room = bytes.size() - kFrameHeaderSize - kFrameTrailerSize;
  if (size > room) {
    return fail(ParsedFrame::State::kTruncated, "truncated: header says " + std::to_string(size) +
                                                    " section bytes, " + std::to_string(room) +
                                                    " follow");
  }
  f.frame_bytes = kFrameHeaderSize + size + kFrameTrailerSize;
  const uint64_t stored = Load<uint64_t>(bytes, kFrameHeaderSize + size);
  if (stored != Fnv1a64(bytes.substr(0, kFrameHeaderSize + size)))
    return fail(ParsedFrame::State::kMismatch, "checksum mismatch");
  const std::string_view body = bytes.substr(kFrameHeaderSize, size);
  size_t pos = 0;
  // Lengths come from the file: compare them with what is left, never pos + n, which can wrap.
  auto take = [&](uint64_t n, std::string_view& out) {
    if (n > body.size() - pos) return false;
    out = body.substr(pos, n);
    pos += n;
    return true;
  };
  for (uint32_t i = 0; i < f.section_count; ++i) {
    std::string_view raw, name, type, value;
    if (!take(4, raw) || !take(Load<uint32_t>(raw, 0), name) || !take(1, type) || !take(8, raw) ||
        !take(Load<uint64_t>(raw, 0), value)) {
      return fail(ParsedFrame::State::kBadSections,
                  "section " + std::to_string(i) + " runs past the frame");
    }
    f.sections.push_back({std::string(name), static_cast<uint8_t>(type[0]), std::string(value)});
  }
  if (pos != body.size())
    return fail(ParsedFrame::State::kBadSections, "trailing bytes after the last section");
  return f;
}

LegacyFrame ParseLegacyFrame(std::string_view bytes) {
  LegacyFrame f;
  const size_t header = bytes.substr(0, 8) == "APLRNCK1" ? 24 : 20;
  if (bytes.size() < header + 8) {
    f.problem = "truncated: " + std::to_string(bytes.size()) + " bytes";
    return f;
  }
  f.magic = std::string(bytes.substr(0, 8));
  f.version = Load<uint32_t>(bytes, 8);
  const uint64_t size = Load<uint64_t>(bytes, header - 8);
  const size_t room = bytes.size() - header - 8;
  if (size != room) {
    f.problem = std::string(size > room ? "truncated" : "padded") + ": header says " +
                std::to_string(size) + " payload bytes, " + std::to_string(room) + " follow";
    return f;
  }
  f.payload = bytes.substr(header, size);
  if (Load<uint64_t>(bytes, header + size) != Fnv1a64(f.payload)) {
    f.problem = "checksum mismatch";
    return f;
  }
  f.ok = true;
  return f;
}

void SectionWriter::Put(std::string_view name, SectionType type, std::string_view value) {
  Append(body_, static_cast<uint32_t>(name.size()));
  body_.append(name);
  Append(body_, static_cast<uint8_t>(type));
  Append(body_, static_cast<uint64_t>(value.size()));
  body_.append(value);
  ++count_;
}

void SectionWriter::PutU64(std::string_view name, uint64_t value) {
  Put(name, SectionType::kU64, {reinterpret_cast<const char*>(&value), sizeof value});
}
void SectionWriter::PutF64(std::string_view name, double value) {
  Put(name, SectionType::kF64, {reinterpret_cast<const char*>(&value), sizeof value});
}
void SectionWriter::PutString(std::string_view name, std::string_view value) {
  Put(name, SectionType::kString, value);
}
void SectionWriter::PutFloats(std::string_view name, std::span<const float> values) {
  Put(name, SectionType::kFloats,
      {reinterpret_cast<const char*>(values.data()), values.size_bytes()});
}
void SectionWriter::PutBytes(std::string_view name, std::string_view value) {
  Put(name, SectionType::kBytes, value);
}

std::string EncodeFrame(const FileKind& kind, uint32_t section_count, std::string_view sections) {
  if (kind.tag.size() != 8)
    throw Error(ErrorCode::kInvalidArgument, "file kind tag must have 8 characters");
  std::string out(kContainerMagic);
  out.append(kind.tag);
  Append(out, kind.version);
  Append(out, section_count);
  Append(out, static_cast<uint64_t>(sections.size()));
  out.append(sections);
  Append(out, Fnv1a64(out));
  return out;
}

std::string SectionWriter::Frame(const FileKind& kind) const {
  return EncodeFrame(kind, count_, body_);
}

void SectionWriter::WriteTo(const std::string& path, const FileKind& kind) const {
  WriteFileAtomically(path, {Frame(kind)});
}

uint64_t SectionWriter::AppendTo(const std::string& path, const FileKind& kind) const {
  const std::string frame = Frame(kind);
  const bool existed = std::filesystem::exists(path);
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) IoFail(path, "cannot open for appending");
  try {
    WriteAll(fd, frame.data(), frame.size(), path);
    if (::fsync(fd) != 0) IoFail(path, "fsync failed");
  } catch (...) {
    ::close(fd);
    throw;
  }
  const off_t end = ::lseek(fd, 0, SEEK_END);
  ::close(fd);
  if (end < 0) IoFail(path, "cannot read the file size");
  if (!existed) SyncDirectoryOf(path);
  return static_cast<uint64_t>(end);
}

std::string ReadWholeFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(ErrorCode::kIo, path + ": cannot open");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

namespace {

// The frame at the start of bytes, checked against kind; Error(kCorrupt) naming source.
ParsedFrame CheckedFrame(std::string_view bytes, const FileKind& kind, const std::string& source) {
  auto corrupt = [&](const std::string& what) {
    return Error(ErrorCode::kCorrupt, source + ": " + std::string(kind.name) + ": " + what);
  };
  ParsedFrame f = ParseFrame(bytes);
  // Kind and version first: a file of another kind or format is named as such, not as damage.
  if (f.state == ParsedFrame::State::kNotContainer) throw corrupt(f.problem);
  if (!f.tag.empty() && f.tag != kind.tag) {
    const FileKind* other = FindFileKind(f.tag);
    // The on-policy learner once wrote its checkpoints as a kind of their own.
    const bool retired = f.tag == "APPOFDC1";
    throw corrupt("wrong kind: the header says '" + Printable(f.tag) + "'" +
                  (other ? " (" + std::string(other->name) + ")" : std::string()) +
                  (retired ? " (an on-policy learner checkpoint of an older build: resume with "
                             "that build, or start afresh)"
                           : std::string()) +
                  ", expected '" + std::string(kind.tag) + "'");
  }
  if (!f.tag.empty() && f.version != kind.version) {
    throw corrupt(
        "format version " + std::to_string(f.version) + ", this build reads " +
        std::to_string(kind.version) +
        (f.version < kind.version ? ": written by an older build" : ": written by a newer build"));
  }
  if (f.state != ParsedFrame::State::kOk) throw corrupt(f.problem);
  return f;
}

}  // namespace

SectionReader::SectionReader(std::string source, const FileKind& kind,
                             std::vector<Section> sections)
    : source_(std::move(source)), kind_name_(kind.name), sections_(std::move(sections)) {
  for (size_t i = 0; i < sections_.size(); ++i) index_[sections_[i].name] = i;
}

SectionReader SectionReader::ReadFile(const std::string& path, const FileKind& kind) {
  return Parse(ReadWholeFile(path), path, kind);
}

SectionReader SectionReader::Parse(std::string_view bytes, const std::string& source,
                                   const FileKind& kind) {
  ParsedFrame f = CheckedFrame(bytes, kind, source);
  if (f.frame_bytes != bytes.size()) {
    throw Error(ErrorCode::kCorrupt, source + ": " + std::string(kind.name) + ": padded: " +
                                         std::to_string(bytes.size() - f.frame_bytes) +
                                         " bytes after the frame");
  }
  return SectionReader(source, kind, std::move(f.sections));
}

std::vector<SectionReader> SectionReader::ReadRecords(const std::string& path, const FileKind& kind,
                                                      uint64_t valid_bytes) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(ErrorCode::kIo, path + ": cannot open");
  auto corrupt = [&](const std::string& what) {
    return Error(ErrorCode::kCorrupt, path + ": " + std::string(kind.name) + ": " + what);
  };
  // valid_bytes comes from a manifest that may be damaged: compare it with the file's size
  // before allocating by it.
  in.seekg(0, std::ios::end);
  const auto size = static_cast<uint64_t>(std::max<std::streamoff>(in.tellg(), 0));
  in.seekg(0);
  std::string bytes(std::min(size, valid_bytes), '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (size < valid_bytes || static_cast<uint64_t>(in.gcount()) != valid_bytes) {
    throw corrupt("shorter (" + std::to_string(std::min<uint64_t>(size, in.gcount())) +
                  " bytes) than the " + std::to_string(valid_bytes) + " its manifest recorded");
  }
  std::vector<SectionReader> records;
  size_t pos = 0;
  while (pos < bytes.size()) {
    const std::string source = path + " (frame at byte " + std::to_string(pos) + ")";
    ParsedFrame f = CheckedFrame(std::string_view(bytes).substr(pos), kind, source);
    pos += f.frame_bytes;
    records.push_back(SectionReader(source, kind, std::move(f.sections)));
  }
  return records;
}

const std::string& SectionReader::Find(std::string_view name, SectionType type) const {
  const auto it = index_.find(name);
  if (it == index_.end()) {
    throw Error(ErrorCode::kCorrupt,
                source_ + ": " + kind_name_ + ": no section '" + std::string(name) + "'");
  }
  const Section& s = sections_[it->second];
  if (s.type != static_cast<uint8_t>(type)) {
    throw Error(ErrorCode::kCorrupt, source_ + ": " + kind_name_ + ": section '" +
                                         std::string(name) + "' is " + SectionTypeName(s.type) +
                                         ", expected " +
                                         SectionTypeName(static_cast<uint8_t>(type)));
  }
  return s.value;
}

const std::string& SectionReader::FindScalar(std::string_view name, SectionType type) const {
  const std::string& v = Find(name, type);
  if (v.size() != 8) {
    throw Error(ErrorCode::kCorrupt,
                source_ + ": section '" + std::string(name) + "' is not 8 bytes");
  }
  return v;
}

uint64_t SectionReader::GetU64(std::string_view name) const {
  return Load<uint64_t>(FindScalar(name, SectionType::kU64), 0);
}

double SectionReader::GetF64(std::string_view name) const {
  return Load<double>(FindScalar(name, SectionType::kF64), 0);
}

std::string SectionReader::GetString(std::string_view name) const {
  return Find(name, SectionType::kString);
}

std::vector<float> SectionReader::GetFloats(std::string_view name) const {
  const std::string& v = Find(name, SectionType::kFloats);
  if (v.size() % sizeof(float) != 0) {
    throw Error(ErrorCode::kCorrupt,
                source_ + ": section '" + std::string(name) + "' is not a float array");
  }
  std::vector<float> out(v.size() / sizeof(float));
  if (!out.empty()) std::memcpy(out.data(), v.data(), v.size());  // data() may be null
  return out;
}

const std::string& SectionReader::GetBytes(std::string_view name) const {
  return Find(name, SectionType::kBytes);
}

void PayloadWriter::PutBytes(std::string_view bytes) {
  Put<uint64_t>(bytes.size());
  out_.append(bytes);
}

std::string PayloadReader::GetBytes() {
  const uint64_t n = Get<uint64_t>();
  Need(n);
  std::string s(in_.substr(pos_, n));
  pos_ += n;
  return s;
}

void PayloadReader::Fail(const char* what) const {
  throw Error(ErrorCode::kCorrupt, source_ + ": " + what);
}

}  // namespace apprentice
