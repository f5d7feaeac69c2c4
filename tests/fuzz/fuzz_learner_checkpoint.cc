// Learner checkpoints (learner/checkpoint_file.h CheckpointReader::ReadFrom) and the typed
// getters. Input: first byte even → the rest is the payload, framed here with a correct header
// and checksum so the record decoder is exercised; odd → the rest is the whole file.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

#include "core/common/error.h"
#include "learner/checkpoint_file.h"
#include "tests/fuzz/fuzz_util.h"

namespace {

// The file layout of learner/checkpoint_file.h: magic | u32 version | u32 record count |
// u64 payload bytes | payload | u64 FNV-1a of the payload.
std::string FrameCheckpoint(std::string_view body) {
  uint32_t count = 0;
  if (body.size() >= 4) {
    std::memcpy(&count, body.data(), 4);
    body.remove_prefix(4);
  }
  std::string out = "APLRNCK1";
  apprentice::fuzz::Append<uint32_t>(out, 1);
  apprentice::fuzz::Append<uint32_t>(out, count);
  apprentice::fuzz::Append<uint64_t>(out, body.size());
  out.append(body);
  apprentice::fuzz::Append<uint64_t>(out, apprentice::Fnv1a64(body));
  return out;
}

template <typename F>
void Try(F&& f) {
  try {
    f();
  } catch (const apprentice::Error&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const std::string_view rest(reinterpret_cast<const char*>(data) + 1, size - 1);
  const std::string path = (apprentice::fuzz::ScratchDir() / "learner.ckpt").string();
  apprentice::fuzz::WriteFile(path, (data[0] & 1) ? std::string(rest) : FrameCheckpoint(rest));
  try {
    const auto reader = apprentice::learner::CheckpointReader::ReadFrom(path);
    // The record names the seed corpus uses (tests/fuzz/make_corpus.cc).
    for (const char* name : {"step", "rate", "algorithm", "values", "actor"}) {
      Try([&] { (void)reader.Has(name); });
      Try([&] { (void)reader.GetU64(name); });
      Try([&] { (void)reader.GetF64(name); });
      Try([&] { (void)reader.GetString(name); });
      Try([&] { (void)reader.GetFloats(name); });
      Try([&] { (void)reader.GetOptimiser(name); });
      Try([&] { (void)reader.GetNormaliser(name); });
    }
  } catch (const apprentice::Error&) {
  }
  return 0;
}
