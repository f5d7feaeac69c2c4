// Keeps freed heap memory in the process instead of handing it back to the kernel at once.
//
// Why: a reader that takes on its own thread (Reader::Wait/Take, the replay server's chunk loop)
// frees the received samples that Cyclone's receive thread allocated, and with coalesced
// wake-ups (core/dds/reader.h) it frees them in batches. glibc returns the top of the receive
// thread's arena to the kernel whenever more than M_TRIM_THRESHOLD (128 KiB by default) is free
// there: an madvise, a TLB shoot-down on the other cores, and page faults when the receive thread
// grows the arena again for the next batch. With 4 KiB chunks that cost ~0.4 page faults per
// chunk and doubled the subscriber's CPU per chunk (perf record on scripts/bench/dds.sh: sysmalloc,
// page faults and madvise ~35% of its samples). The thresholds set here are those glibc's own
// dynamic adjustment reaches after it freed one large block (mmap 32 MiB, trim 64 MiB), fixed
// from the start, so a process keeps at most 64 MiB of freed memory per arena for reuse.
#pragma once

namespace apprentice::dds {

// Idempotent and thread-safe; does nothing where the C library is not glibc.
void RetainFreedHeap();

}  // namespace apprentice::dds
