// Denormal floats are flushed to zero in every apprentice process.
//
// Why: trained weights go denormal (below 1.2e-38 in float32): L2 regularisation and Adam shrink
// weights, moments and gradients that no longer learn geometrically towards zero, and products
// of such values with activations and gradients are denormal too. On many Intel cores an
// operation with a denormal operand or result costs a microcode assist of ~100 cycles instead of
// one: the DDPGfD learner on configs/hopper-sparse3-ddpgfd.yaml (Intel Xeon) ran 36 updates/s,
// 76 % of it in OpenBLAS's sgemm kernel, and 148 updates/s with flush-to-zero (FTZ: denormal
// results become 0) and denormals-are-zero (DAZ: denormal operands read as 0) set. Random
// weights, as in nets_bench, never go denormal, so benchmarks of fresh networks do not show it
// (scripts/bench.sh nets plants denormals to measure it). The learning math needs no value
// below 1e-38: a weight, moment or gradient that small adds nothing to a float32 sum of normal
// values. (In double, as MuJoCo computes, the bound is 2.2e-308.)
//
// What is set: FTZ and DAZ in the SSE control register (MXCSR) on x86-64, which covers SSE,
// AVX and AVX-512 arithmetic, float and double (not x87 code, which float32 math does not use).
// MXCSR belongs to a thread; on Linux a new thread starts with its creator's, so setting it
// first thing in main (runtime::RunGuarded) covers every std::thread, DDS and MuJoCo thread
// started later. OpenBLAS's worker threads are the exception: its library constructor starts
// them before main, and Debian's OpenBLAS (0.3.21, built without CONSISTENT_FPCSR) does not
// hand the caller's MXCSR to them with each job (its library holds no ldmxcsr), so
// FlushDenormals restarts that pool from the calling thread. Elsewhere (not x86-64) these
// functions change nothing, and FlushDenormals and DenormalsFlushed return false.
#pragma once

namespace apprentice::runtime {

// Sets FTZ and DAZ in this thread's MXCSR, then restarts OpenBLAS's worker threads (when the
// BLAS library is OpenBLAS; looked up at run time, as LimitBlasThreads does) so that they are
// created again by this thread and inherit it. Call it before other threads use BLAS: the
// restart joins the workers. Returns whether FTZ and DAZ are now set in this thread.
bool FlushDenormals();

// Whether FTZ and DAZ are both set in this thread's MXCSR.
bool DenormalsFlushed();

// Clears FTZ and DAZ in this thread's MXCSR only (OpenBLAS's workers keep theirs): for
// benchmarks that compare both modes on one thread.
void KeepDenormals();

}  // namespace apprentice::runtime
