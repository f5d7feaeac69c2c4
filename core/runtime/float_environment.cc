#include "core/runtime/float_environment.h"

#include <dlfcn.h>

#if defined(__x86_64__) || defined(_M_X64)
#include <pmmintrin.h>
#include <xmmintrin.h>
#define APPRENTICE_HAS_MXCSR 1
#else
#define APPRENTICE_HAS_MXCSR 0
#endif

namespace apprentice::runtime {
namespace {

#if APPRENTICE_HAS_MXCSR
constexpr unsigned kFlushBits = _MM_FLUSH_ZERO_ON | _MM_DENORMALS_ZERO_ON;  // bits 15 and 6
#endif

// Joins OpenBLAS's worker threads and starts as many again from this thread, at once rather than
// at the next threaded BLAS call, so that it is this thread that creates them. Both functions
// are exported by OpenBLAS (any other BLAS: nothing to do).
void RestartBlasThreads() {
  using Call = int (*)();
  auto shutdown = reinterpret_cast<Call>(dlsym(RTLD_DEFAULT, "blas_thread_shutdown_"));
  auto init = reinterpret_cast<Call>(dlsym(RTLD_DEFAULT, "blas_thread_init"));
  if (shutdown == nullptr || init == nullptr) return;
  shutdown();
  init();
}

}  // namespace

bool FlushDenormals() {
#if APPRENTICE_HAS_MXCSR
  _mm_setcsr(_mm_getcsr() | kFlushBits);
  RestartBlasThreads();
  return DenormalsFlushed();
#else
  return false;
#endif
}

bool DenormalsFlushed() {
#if APPRENTICE_HAS_MXCSR
  return (_mm_getcsr() & kFlushBits) == kFlushBits;
#else
  return false;
#endif
}

void KeepDenormals() {
#if APPRENTICE_HAS_MXCSR
  _mm_setcsr(_mm_getcsr() & ~kFlushBits);
#endif
}

}  // namespace apprentice::runtime
