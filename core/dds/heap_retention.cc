#include "core/dds/heap_retention.h"

#include <mutex>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace apprentice::dds {

void RetainFreedHeap() {
#if defined(__GLIBC__)
  static std::once_flag once;
  std::call_once(once, [] {
    // Setting either turns glibc's dynamic thresholds off: set both to where they would end.
    mallopt(M_MMAP_THRESHOLD, 32 << 20);
    mallopt(M_TRIM_THRESHOLD, 64 << 20);
  });
#endif
}

}  // namespace apprentice::dds
