// The config parser: YAML text into a Config (Config::FromString), then every leaf read as every
// type a settings reader may ask for, overrides and the YAML round trip. Bad input must be an
// apprentice::Error.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "core/common/config.h"
#include "core/common/error.h"

namespace {

template <typename T>
void TryGet(const apprentice::Config& c, const std::string& key) {
  try {
    (void)c.Get<T>(key);
  } catch (const apprentice::Error&) {
  }
  try {
    (void)c.Get<T>(key, T{});
  } catch (const apprentice::Error&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  // Text after a NUL byte is one override per line ("a.b=value"), as --set passes them.
  const size_t nul = input.find('\0');
  const std::string_view yaml = input.substr(0, nul);
  const std::string_view overrides = nul == std::string_view::npos ? "" : input.substr(nul + 1);
  try {
    apprentice::Config c = apprentice::Config::FromString(yaml, "fuzz.yaml");
    size_t start = 0;
    while (start < overrides.size()) {
      size_t end = overrides.find('\n', start);
      if (end == std::string_view::npos) end = overrides.size();
      try {
        c.ApplyOverride(overrides.substr(start, end - start));
      } catch (const apprentice::Error&) {
      }
      start = end + 1;
    }
    std::vector<std::string> sections = c.TopLevelKeys();
    sections.push_back("");
    std::vector<std::string> keys = c.LeafKeys(sections);
    if (keys.size() > 64) keys.resize(64);
    for (const std::string& key : keys) {
      (void)c.Has(key);
      TryGet<bool>(c, key);
      TryGet<int>(c, key);
      TryGet<unsigned>(c, key);
      TryGet<int64_t>(c, key);
      TryGet<uint64_t>(c, key);
      TryGet<float>(c, key);
      TryGet<double>(c, key);
      TryGet<std::string>(c, key);
      TryGet<std::vector<int>>(c, key);
      TryGet<std::vector<double>>(c, key);
      TryGet<std::vector<std::string>>(c, key);
      try {
        (void)c.Get<int>(key, apprentice::KeyDoc{"fuzz", 0.0, 10.0});
      } catch (const apprentice::Error&) {
      }
    }
    for (const std::string& s : c.TopLevelKeys()) {
      try {
        (void)c.Section(s).ToYaml();
      } catch (const apprentice::Error&) {
      }
    }
    const std::string text = c.ToYaml();
    (void)c.Hash();
    (void)apprentice::Config::FromString(text, "fuzz round trip");
  } catch (const apprentice::Error&) {
  }
  return 0;
}
