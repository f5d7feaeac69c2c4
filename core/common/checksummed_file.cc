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
  // Make the rename itself durable.
  const std::filesystem::path dir =
      target.has_parent_path() ? target.parent_path() : std::filesystem::path(".");
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

void WriteChecksummedFile(const std::string& path, std::string_view magic, uint32_t version,
                          std::string_view payload) {
  if (magic.size() != 8)
    throw Error(ErrorCode::kInvalidArgument, "file magic must have 8 characters");
  std::string header(magic);
  header.append(reinterpret_cast<const char*>(&version), sizeof version);
  const uint64_t size = payload.size();
  header.append(reinterpret_cast<const char*>(&size), sizeof size);
  const uint64_t checksum = Fnv1a64(payload);
  WriteFileAtomically(
      path, {header, payload,
             std::string_view(reinterpret_cast<const char*>(&checksum), sizeof checksum)});
}

std::string ReadChecksummedFile(const std::string& path, std::string_view magic, uint32_t version) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(ErrorCode::kIo, path + ": cannot open");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string bytes = buffer.str();
  auto corrupt = [&](const std::string& what) {
    return Error(ErrorCode::kCorrupt, path + ": " + what);
  };
  constexpr size_t kHeader = 8 + sizeof(uint32_t) + sizeof(uint64_t);
  if (bytes.size() < kHeader + sizeof(uint64_t))
    throw corrupt("truncated (shorter than its header)");
  if (std::string_view(bytes).substr(0, 8) != magic)
    throw corrupt("not a file of this kind (wrong magic)");
  uint32_t file_version;
  uint64_t size;
  std::memcpy(&file_version, bytes.data() + 8, sizeof file_version);
  std::memcpy(&size, bytes.data() + 12, sizeof size);
  if (file_version != version)
    throw corrupt("format version " + std::to_string(file_version) + ", expected " +
                  std::to_string(version));
  if (size != bytes.size() - kHeader - sizeof(uint64_t))
    throw corrupt("truncated or padded: header says " + std::to_string(size) +
                  " payload bytes, file has " +
                  std::to_string(bytes.size() - kHeader - sizeof(uint64_t)));
  std::string payload = bytes.substr(kHeader, size);
  uint64_t checksum;
  std::memcpy(&checksum, bytes.data() + kHeader + size, sizeof checksum);
  if (checksum != Fnv1a64(payload)) throw corrupt("checksum mismatch");
  return payload;
}

namespace {

std::string RecordHeader(std::string_view magic, uint32_t version, uint64_t size) {
  if (magic.size() != 8)
    throw Error(ErrorCode::kInvalidArgument, "file magic must have 8 characters");
  std::string header(magic);
  header.append(reinterpret_cast<const char*>(&version), sizeof version);
  header.append(reinterpret_cast<const char*>(&size), sizeof size);
  return header;
}

}  // namespace

uint64_t AppendChecksummedRecord(const std::string& path, std::string_view magic, uint32_t version,
                                 std::string_view payload) {
  const std::string header = RecordHeader(magic, version, payload.size());
  const uint64_t checksum = Fnv1a64(payload);
  const bool existed = std::filesystem::exists(path);
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) IoFail(path, "cannot open for appending");
  try {
    WriteAll(fd, header.data(), header.size(), path);
    WriteAll(fd, payload.data(), payload.size(), path);
    WriteAll(fd, reinterpret_cast<const char*>(&checksum), sizeof checksum, path);
    if (::fsync(fd) != 0) IoFail(path, "fsync failed");
  } catch (...) {
    ::close(fd);
    throw;
  }
  const off_t end = ::lseek(fd, 0, SEEK_END);
  ::close(fd);
  if (end < 0) IoFail(path, "cannot read the file size");
  if (!existed) {
    const std::filesystem::path parent = std::filesystem::path(path).parent_path();
    const std::string dir = parent.empty() ? std::string(".") : parent.string();
    const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dfd >= 0) {
      ::fsync(dfd);
      ::close(dfd);
    }
  }
  return static_cast<uint64_t>(end);
}

std::vector<std::string> ReadChecksummedRecords(const std::string& path, std::string_view magic,
                                                uint32_t version, uint64_t valid_bytes) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(ErrorCode::kIo, path + ": cannot open");
  auto corrupt = [&](const std::string& what) {
    return Error(ErrorCode::kCorrupt, path + ": " + what);
  };
  // valid_bytes comes from a manifest that may be damaged: compare it with the file's size
  // before allocating by it.
  in.seekg(0, std::ios::end);
  const auto size = static_cast<uint64_t>(std::max<std::streamoff>(in.tellg(), 0));
  in.seekg(0);
  if (size < valid_bytes) {
    throw corrupt("shorter (" + std::to_string(size) + " bytes) than the " +
                  std::to_string(valid_bytes) + " its manifest recorded");
  }
  std::string bytes(valid_bytes, '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(valid_bytes));
  if (static_cast<uint64_t>(in.gcount()) != valid_bytes) {
    throw corrupt("shorter (" + std::to_string(in.gcount()) + " bytes) than the " +
                  std::to_string(valid_bytes) + " its manifest recorded");
  }
  constexpr size_t kHeader = 8 + sizeof(uint32_t) + sizeof(uint64_t);
  std::vector<std::string> records;
  size_t pos = 0;
  while (pos < bytes.size()) {
    const std::string at = " (record at byte " + std::to_string(pos) + ")";
    if (bytes.size() - pos < kHeader + sizeof(uint64_t)) throw corrupt("truncated record" + at);
    if (std::string_view(bytes).substr(pos, 8) != magic) throw corrupt("wrong record magic" + at);
    uint32_t record_version;
    uint64_t size;
    std::memcpy(&record_version, bytes.data() + pos + 8, sizeof record_version);
    std::memcpy(&size, bytes.data() + pos + 12, sizeof size);
    if (record_version != version) {
      throw corrupt("record format version " + std::to_string(record_version) + ", expected " +
                    std::to_string(version) + at);
    }
    if (size > bytes.size() - pos - kHeader - sizeof(uint64_t))
      throw corrupt("truncated record" + at);
    std::string payload = bytes.substr(pos + kHeader, size);
    uint64_t checksum;
    std::memcpy(&checksum, bytes.data() + pos + kHeader + size, sizeof checksum);
    if (checksum != Fnv1a64(payload)) throw corrupt("checksum mismatch" + at);
    records.push_back(std::move(payload));
    pos += kHeader + size + sizeof(uint64_t);
  }
  return records;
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
