// A child process for integration tests: waited for with a timeout, killed (SIGKILL, with its
// process group) if still running when the object dies, so a failing test leaves no strays. It
// also dies with the test binary (PR_SET_PDEATHSIG): a test killed by ctest's timeout or by hand
// leaves no server running. `/bin/sh -c CMD` children keep this because dash execs the last
// command of -c in place; the process group covers shells that fork instead.
#pragma once

#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace apprentice::testing {

class ChildProcess {
 public:
  ChildProcess(const std::string& program, const std::vector<std::string>& args) {
    std::vector<std::string> argv_storage{program};
    argv_storage.insert(argv_storage.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : argv_storage) argv.push_back(a.data());
    argv.push_back(nullptr);
    const pid_t parent = getpid();
    pid_ = fork();
    if (pid_ < 0) throw std::runtime_error("cannot fork for " + program);
    if (pid_ == 0) {
      // Only async-signal-safe calls between fork and exec (the test binary has threads).
      setpgid(0, 0);
      prctl(PR_SET_PDEATHSIG, SIGKILL);
      if (getppid() != parent) _exit(127);  // the parent died before prctl took effect
      execve(program.c_str(), argv.data(), environ);
      _exit(127);  // exec failed: the exit code says so, as a shell's would
    }
    setpgid(pid_, pid_);  // also from this side, so the group exists before we might signal it
  }
  ~ChildProcess() {
    if (pid_ > 0 && !exit_code_) {
      kill(-pid_, SIGKILL);
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  // Exit code (128 + signal when killed by one), or nullopt if still running at the timeout.
  std::optional<int> Wait(std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (!exit_code_) {
      int status = 0;
      const pid_t r = waitpid(pid_, &status, WNOHANG);
      if (r == pid_) {
        exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        break;
      }
      if (std::chrono::steady_clock::now() >= deadline) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return exit_code_;
  }

  void Signal(int sig) {
    if (!exit_code_) kill(pid_, sig);
  }
  pid_t pid() const { return pid_; }

 private:
  pid_t pid_ = -1;
  std::optional<int> exit_code_;
};

// A run id unique to this test process, so concurrent tests never share a DDS partition.
inline std::string UniqueRunId(const std::string& prefix) {
  return prefix + "-" + std::to_string(getpid()) + "-" +
         std::to_string(std::chrono::steady_clock::now().time_since_epoch().count() % 1000000007);
}

}  // namespace apprentice::testing
