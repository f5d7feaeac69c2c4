// Counters in a small memory-mapped file, so that they outlive the process that counts: after a
// kill -9 or a crash, its restarted successor reads what was counted up to the last moment.
// The replay server counts the steps handed to its tables this way (those inserted or in hand
// after its last checkpoint are then counted as lost, not silently gone); actors keep their step
// counts (a restarted actor goes on counting where it stopped). The file lives in the page cache:
// it survives the process, not a machine crash.
//
// Layout: an 8-byte magic naming the kind, then `slots` u64 counters. Thread-safety: Set() from
// one thread per slot (relaxed atomic stores); previous() is fixed at construction.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace apprentice {

class PersistentCounters {
 public:
  // Maps path, creating it when missing; a file of another kind or size starts at zeros.
  // Error(kIo) naming the file. magic must have 8 characters.
  PersistentCounters(const std::string& path, std::string_view magic, size_t slots);
  ~PersistentCounters();
  PersistentCounters(const PersistentCounters&) = delete;
  PersistentCounters& operator=(const PersistentCounters&) = delete;

  size_t slots() const { return previous_.size(); }
  // What `slot` held when the file was opened (0 for a new file; 0 beyond slots()).
  uint64_t previous(size_t slot) const { return slot < previous_.size() ? previous_[slot] : 0; }
  // Stores a counter (ignored beyond slots()).
  void Set(size_t slot, uint64_t value);

 private:
  std::vector<uint64_t> previous_;
  uint64_t* counts_ = nullptr;  // into the mapping
  void* map_ = nullptr;
  size_t bytes_ = 0;
};

}  // namespace apprentice
