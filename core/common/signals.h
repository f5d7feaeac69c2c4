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

// When $APPRENTICE_DIE_WITH_PARENT is set (the launcher sets it for its children): SIGTERM
// arrives when the parent process dies (Linux parent-death signal), so a killed launcher leaves
// no process training without a budget; each stops through its normal, checkpointing path. A
// parent that died before this call counts too. No-op otherwise (a process started by hand
// outlives its shell as usual).
void TerminateWithParent();

}  // namespace apprentice
