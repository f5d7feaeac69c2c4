// SIGINT/SIGTERM handling for the long-running processes: the handler only sets a flag that the
// main loop polls (no work in signal context), so shutdown always goes through the normal path
// that checkpoints and closes DDS entities.
#pragma once

namespace apprentice {

// Installs handlers for SIGINT and SIGTERM (idempotent). SIGPIPE is ignored.
void InstallTerminationHandlers();
// True once SIGINT or SIGTERM arrived (or RequestTermination was called).
bool TerminationRequested();
// Number of the signal received, 0 if none.
int TerminationSignal();
void RequestTermination();

}  // namespace apprentice
