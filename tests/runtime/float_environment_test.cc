// Flushing denormals must reach every thread that computes: this thread, OpenBLAS's worker
// threads (started before, as OpenBLAS's library constructor starts them before main) and threads
// started after. Each product below has an exact result of 0 with FTZ/DAZ on and a nonzero one
// without, checked on every element, so the tests hold on any x86-64 CPU, fast denormals or not.
// Each test first restarts OpenBLAS's workers from this thread with flushing off.
#include "core/runtime/float_environment.h"

#include <dlfcn.h>
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <filesystem>
#include <thread>

#include "core/runtime/process_main.h"

namespace apprentice::runtime {
namespace {

#if defined(__x86_64__) || defined(_M_X64)

constexpr int kN = 256;  // 256^3: OpenBLAS splits the product over its threads
// Denormal operands (DAZ): 1e-39 * 1e30 is 1e-9 each, 0 when 1e-39 reads as 0.
constexpr float kDenormal = 1e-39f, kHuge = 1e30f;
// Denormal results (FTZ): 1e-20 * 1e-20 = 1e-40 each, 0 when flushed; without, the sums of 256
// of them are ~2.6e-38.
constexpr float kTiny = 1e-20f;
static_assert(kDenormal > 0.0f && kDenormal < 1.17549435e-38f);

// How many elements of a * b are not exactly 0, a and b filled with the given values.
Eigen::Index NonzeroProducts(float a_value, float b_value) {
  const Eigen::MatrixXf a = Eigen::MatrixXf::Constant(kN, kN, a_value);
  const Eigen::MatrixXf b = Eigen::MatrixXf::Constant(kN, kN, b_value);
  Eigen::MatrixXf c(kN, kN);
  c.noalias() = a * b;  // EIGEN_USE_BLAS: OpenBLAS's sgemm
  return (c.array() != 0.0f).count();
}

int ThreadsOfThisProcess() {
  int n = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator("/proc/self/task")) ++n;
  return n;
}

template <typename F>
F Lookup(const char* name) {
  return reinterpret_cast<F>(dlsym(RTLD_DEFAULT, name));
}

// Clears FTZ/DAZ here and restarts OpenBLAS's workers from this thread, `threads` in all, so
// that they start unflushed, as before main. False when the BLAS library is not OpenBLAS.
bool StartUnflushedBlasThreads(int threads) {
  auto set_threads = Lookup<void (*)(int)>("openblas_set_num_threads");
  auto shutdown = Lookup<int (*)()>("blas_thread_shutdown_");
  auto init = Lookup<int (*)()>("blas_thread_init");
  if (set_threads == nullptr || shutdown == nullptr || init == nullptr) return false;
  KeepDenormals();
  set_threads(threads);
  shutdown();
  init();
  return true;
}

// The products in this float environment: both exact 0 when every BLAS thread flushes.
void ExpectFlushedProducts(const char* where) {
  EXPECT_EQ(NonzeroProducts(kDenormal, kHuge), 0) << "DAZ missing in a BLAS thread, " << where;
  EXPECT_EQ(NonzeroProducts(kTiny, kTiny), 0) << "FTZ missing in a BLAS thread, " << where;
}

bool FlushedInNewThread() {
  bool flushed = false;
  std::thread([&] { flushed = DenormalsFlushed(); }).join();
  return flushed;
}

TEST(FloatEnvironmentTest, FlushDenormalsReachesBlasWorkersAndNewThreads) {
  if (!StartUnflushedBlasThreads(2)) GTEST_SKIP() << "the BLAS library is not OpenBLAS";
  ASSERT_FALSE(DenormalsFlushed());
  ASSERT_GE(ThreadsOfThisProcess(), 2) << "OpenBLAS started no worker thread";
  ASSERT_EQ(NonzeroProducts(kDenormal, kHuge), kN * kN);
  ASSERT_EQ(NonzeroProducts(kTiny, kTiny), kN * kN);

  ASSERT_TRUE(FlushDenormals());
  EXPECT_TRUE(DenormalsFlushed());
  ExpectFlushedProducts("2 threads");
  EXPECT_TRUE(FlushedInNewThread());
  // Workers added later are started by this thread, flushed too.
  Lookup<void (*)(int)>("openblas_set_num_threads")(3);
  ExpectFlushedProducts("3 threads");
}

// The path every process main takes.
TEST(FloatEnvironmentTest, RunGuardedFlushesBeforeItsBodyRuns) {
  if (!StartUnflushedBlasThreads(2)) GTEST_SKIP() << "the BLAS library is not OpenBLAS";
  ASSERT_EQ(NonzeroProducts(kDenormal, kHuge), kN * kN);
  CommonOptions common;
  common.blas_threads = 2;
  common.log_level = "warn";
  const int code = RunGuarded("float-environment-test", common, [] {
    EXPECT_TRUE(DenormalsFlushed());
    ExpectFlushedProducts("in RunGuarded's body");
    EXPECT_TRUE(FlushedInNewThread());
    return 0;
  });
  EXPECT_EQ(code, 0);
}

#else

TEST(FloatEnvironmentTest, NothingToSetOffX86) {
  EXPECT_FALSE(FlushDenormals());
  EXPECT_FALSE(DenormalsFlushed());
}

#endif

}  // namespace
}  // namespace apprentice::runtime
