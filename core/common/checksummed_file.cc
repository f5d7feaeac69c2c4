#include "core/common/checksummed_file.h"

#include <fcntl.h>
#include <unistd.h>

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
  const std::filesystem::path dir = target.has_parent_path() ? target.parent_path() : std::filesystem::path(".");
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

void WriteChecksummedFile(const std::string& path, std::string_view magic, uint32_t version,
                          std::string_view payload) {
  if (magic.size() != 8) throw Error(ErrorCode::kInvalidArgument, "file magic must have 8 characters");
  std::string header(magic);
  header.append(reinterpret_cast<const char*>(&version), sizeof version);
  const uint64_t size = payload.size();
  header.append(reinterpret_cast<const char*>(&size), sizeof size);
  const uint64_t checksum = Fnv1a64(payload);
  WriteFileAtomically(path, {header, payload,
                             std::string_view(reinterpret_cast<const char*>(&checksum), sizeof checksum)});
}

std::string ReadChecksummedFile(const std::string& path, std::string_view magic, uint32_t version) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(ErrorCode::kIo, path + ": cannot open");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string bytes = buffer.str();
  auto corrupt = [&](const std::string& what) { return Error(ErrorCode::kCorrupt, path + ": " + what); };
  constexpr size_t kHeader = 8 + sizeof(uint32_t) + sizeof(uint64_t);
  if (bytes.size() < kHeader + sizeof(uint64_t)) throw corrupt("truncated (shorter than its header)");
  if (std::string_view(bytes).substr(0, 8) != magic) throw corrupt("not a file of this kind (wrong magic)");
  uint32_t file_version;
  uint64_t size;
  std::memcpy(&file_version, bytes.data() + 8, sizeof file_version);
  std::memcpy(&size, bytes.data() + 12, sizeof size);
  if (file_version != version)
    throw corrupt("format version " + std::to_string(file_version) + ", expected " + std::to_string(version));
  if (size != bytes.size() - kHeader - sizeof(uint64_t))
    throw corrupt("truncated or padded: header says " + std::to_string(size) + " payload bytes, file has " +
                  std::to_string(bytes.size() - kHeader - sizeof(uint64_t)));
  std::string payload = bytes.substr(kHeader, size);
  uint64_t checksum;
  std::memcpy(&checksum, bytes.data() + kHeader + size, sizeof checksum);
  if (checksum != Fnv1a64(payload)) throw corrupt("checksum mismatch");
  return payload;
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

void PayloadReader::Fail(const char* what) const { throw Error(ErrorCode::kCorrupt, source_ + ": " + what); }

}  // namespace apprentice
