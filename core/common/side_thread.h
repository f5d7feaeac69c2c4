// One persistent thread that runs a job beside the calling thread: the caller starts the job,
// does its own share of the work, then waits for the job. Used where two halves of one step are
// independent (the twin critics of the DDPGfD learner) and a second core is free; a thread made
// per job would cost tens of microseconds on every update.
//
// Floating point: the thread is created by the constructor's caller and starts with its MXCSR
// (flush-to-zero and denormals-are-zero, core/runtime/float_environment.h), so construct it after
// that is set (every apprentice process sets it first thing in main).
#pragma once

#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>

namespace apprentice {

class SideThread {
 public:
  SideThread();
  ~SideThread();
  SideThread(const SideThread&) = delete;
  SideThread& operator=(const SideThread&) = delete;

  // Starts job on the side thread. At most one job at a time: call Wait() before the next Start.
  void Start(std::function<void()> job);
  // Blocks until the started job has finished (returns at once if none was started), then
  // rethrows what the job threw. Jobs are computations that end; a job that never returns is a
  // bug, so there is no timeout.
  void Wait();

 private:
  void Loop();

  std::mutex mutex_;
  std::condition_variable cv_;
  std::function<void()> job_;
  bool busy_ = false, stop_ = false;
  std::exception_ptr error_;
  std::thread thread_;  // last: it starts once the members above exist
};

}  // namespace apprentice
