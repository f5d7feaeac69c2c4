// Replay checkpoints: the state of every table in one binary file.
//
// File layout (little-endian): magic "APRPLAY1" (8 bytes) · format version u32 · table count u32
// · payload size u64 · payload · FNV-1a 64 of the payload u64. A file that is shorter or longer
// than its header says, or whose checksum differs, is Error(kCorrupt) naming the file — never
// loaded. Inside the payload every length is bounds-checked as well (Error(kCorrupt)).
//
// Writing is atomic: "<path>.tmp.<pid>" is written, fsync'ed, renamed over path, and the
// directory fsync'ed, so a crash leaves either the old checkpoint or the new one.
// The tables' locks are not held here: Table::Checkpoint() copies under the lock, and these
// functions serialise the copies. Thread-safe (no shared state).
#pragma once

#include <string>
#include <vector>

#include "replay_server/table.h"

namespace apprentice::replay {

// Error(kIo) when the file cannot be written.
void WriteCheckpoint(const std::string& path, const std::vector<TableState>& tables);
// Error(kIo) when the file cannot be opened, Error(kCorrupt) when it is damaged.
std::vector<TableState> ReadCheckpoint(const std::string& path);

// FNV-1a 64 over bytes, incremental (same constants as apprentice::Fnv1a64).
uint64_t Fnv1a64Update(uint64_t hash, const void* data, size_t size);
inline constexpr uint64_t kFnvOffset = 1469598103934665603ULL;

}  // namespace apprentice::replay
