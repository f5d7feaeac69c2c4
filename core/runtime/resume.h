// --resume, the same way for every role: a missing or unreadable checkpoint is an error that
// names the file (exit 2), so a resumed run never starts from scratch silently; --allow-fresh
// turns it into a warning and a fresh start (what a supervisor wants for a role that crashed
// before its first checkpoint).
#pragma once

#include <functional>
#include <string>

namespace apprentice::runtime {

// Restores `path` with `restore` when it exists. Missing: Error(kConfig) naming the file and
// the flag, unless allow_fresh (a warning; returns false). An Error thrown by restore becomes
// Error(kDataFile) naming the file, except that with allow_fresh a file that fails its checksum
// or is truncated (kCorrupt, kIo: thrown before any state is restored) gives a warning and
// false (the caller starts fresh). True when restored.
bool ResumeFrom(const std::string& path, const std::string& role, bool allow_fresh,
                const std::function<void()>& restore);

}  // namespace apprentice::runtime
