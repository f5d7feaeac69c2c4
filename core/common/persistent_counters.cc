#include "core/common/persistent_counters.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>

#include "core/common/error.h"

namespace apprentice {

PersistentCounters::PersistentCounters(const std::string& path, std::string_view magic,
                                       size_t slots)
    : previous_(slots, 0), bytes_(8 + slots * sizeof(uint64_t)) {
  if (magic.size() != 8)
    throw Error(ErrorCode::kInvalidArgument, "counter file magic must have 8 characters");
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0)
    throw Error(ErrorCode::kIo, path + ": cannot open the counter file: " + std::strerror(errno));
  struct stat st {};
  const bool sized = ::fstat(fd, &st) == 0 && static_cast<size_t>(st.st_size) == bytes_;
  if (!sized && ::ftruncate(fd, static_cast<off_t>(bytes_)) != 0) {
    ::close(fd);
    throw Error(ErrorCode::kIo, path + ": cannot size the counter file: " + std::strerror(errno));
  }
  map_ = ::mmap(nullptr, bytes_, PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
  ::close(fd);
  if (map_ == MAP_FAILED) {
    map_ = nullptr;
    throw Error(ErrorCode::kIo, path + ": cannot map the counter file: " + std::strerror(errno));
  }
  auto* bytes = static_cast<char*>(map_);
  counts_ = reinterpret_cast<uint64_t*>(bytes + 8);
  if (sized && std::memcmp(bytes, magic.data(), 8) == 0) {
    for (size_t i = 0; i < slots; ++i) previous_[i] = std::atomic_ref<uint64_t>(counts_[i]).load();
  } else {
    std::memset(bytes, 0, bytes_);
    std::memcpy(bytes, magic.data(), 8);
  }
}

PersistentCounters::~PersistentCounters() {
  if (map_ != nullptr) ::munmap(map_, bytes_);
}

void PersistentCounters::Set(size_t slot, uint64_t value) {
  if (slot < previous_.size())
    std::atomic_ref<uint64_t>(counts_[slot]).store(value, std::memory_order_relaxed);
}

}  // namespace apprentice
