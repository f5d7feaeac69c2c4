// Shared helpers of the libFuzzer targets: a private scratch directory per fuzzing process, plain
// (unsynced) file writes, and the checksummed framing of core/common/checksummed_file.h, so a
// target can wrap fuzzed payloads in a valid frame and reach the payload decoders past the
// checksum.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include "core/common/config.h"

namespace apprentice::fuzz {

// A directory of this process, created once and removed at exit; one per fuzzing process so
// parallel jobs (-jobs=N) never share files.
inline const std::filesystem::path& ScratchDir() {
  static const std::filesystem::path dir = [] {
    auto d =
        std::filesystem::temp_directory_path() / ("apprentice_fuzz_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  static const struct Cleanup {
    ~Cleanup() {
      std::error_code ec;
      std::filesystem::remove_all(dir, ec);
    }
  } cleanup;
  return dir;
}

// No fsync and no rename: the readers under test only read, and fuzzing must stay fast.
inline void WriteFile(const std::filesystem::path& path, std::string_view bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

template <typename T>
void Append(std::string& out, T v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof v);
}

// magic (8 bytes) · version u32 · payload size u64 · payload · FNV-1a 64 of payload u64: the
// frame of WriteChecksummedFile and of each AppendChecksummedRecord record.
inline std::string Frame(std::string_view magic, uint32_t version, std::string_view payload) {
  std::string out(magic.substr(0, 8));
  out.resize(8, '\0');
  Append<uint32_t>(out, version);
  Append<uint64_t>(out, payload.size());
  out.append(payload);
  Append<uint64_t>(out, Fnv1a64(payload));
  return out;
}

// The payloads of a framed file (the seed generator unwraps files the project wrote).
inline std::vector<std::string> Unframe(std::string_view file) {
  std::vector<std::string> payloads;
  size_t pos = 0;
  while (file.size() - pos >= 20 + 8) {
    uint64_t size = 0;
    std::memcpy(&size, file.data() + pos + 12, 8);
    if (size > file.size() - pos - 28) break;
    payloads.emplace_back(file.substr(pos + 20, size));
    pos += 28 + size;
  }
  return payloads;
}

inline std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace apprentice::fuzz
