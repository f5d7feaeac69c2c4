#include "core/common/signals.h"

#include <sys/prctl.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstdlib>

namespace apprentice {
namespace {
// The one process-wide state a signal handler may touch.
std::atomic<int> g_signal{0};
std::atomic<bool> g_requested{false};

void OnSignal(int sig) {
  g_signal.store(sig);
  g_requested.store(true);
}
}  // namespace

void InstallTerminationHandlers() {
  struct sigaction action {};
  action.sa_handler = OnSignal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  std::signal(SIGPIPE, SIG_IGN);
}

bool TerminationRequested() { return g_requested.load(); }
int TerminationSignal() { return g_signal.load(); }
void RequestTermination() { g_requested.store(true); }

void TerminateWithParent() {
  const char* parent = std::getenv("APPRENTICE_DIE_WITH_PARENT");
  if (parent == nullptr || *parent == '\0') return;
  prctl(PR_SET_PDEATHSIG, SIGTERM);
  // The value is the parent's pid: if it is no longer our parent, it died before prctl.
  const long expected = std::atol(parent);
  if (expected > 0 && getppid() != static_cast<pid_t>(expected)) RequestTermination();
}

}  // namespace apprentice
