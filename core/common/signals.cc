#include "core/common/signals.h"

#include <atomic>
#include <csignal>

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

}  // namespace apprentice
