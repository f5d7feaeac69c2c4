// Experiment configuration: a YAML document with dotted-key access and command-line overrides.
// Every error names the source file and the field, e.g.
//   "configs/hopper.yaml: field 'replay.capacity': expected an integer, got 'lots'".
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace apprentice {

class Config {
 public:
  Config() = default;
  // Throws Error(kConfig) naming the file when it cannot be read or parsed.
  static Config LoadFile(const std::string& path);
  // source names the text in error messages (a file name, "run config topic", ...).
  static Config FromString(std::string_view yaml, std::string source);

  // "a.b.c=value": sets a field (creating sections), value parsed as YAML (so 3, 0.1, true,
  // [1, 2] keep their types). Throws Error(kConfig) on a malformed override.
  void ApplyOverride(std::string_view assignment);

  bool Has(std::string_view key) const;
  // Required field: throws Error(kConfig) when missing or of the wrong type.
  template <typename T>
  T Get(std::string_view key) const;
  // Optional field: the fallback when missing; still throws when present but of the wrong type.
  template <typename T>
  T Get(std::string_view key, const T& fallback) const;

  // A sub-section as its own Config (same source, key prefix kept for error messages).
  Config Section(std::string_view key) const;
  std::string ToYaml() const;
  const std::string& source() const { return source_; }
  // Stable 64-bit hash of the YAML text, for the run config topic.
  uint64_t Hash() const;

 private:
  Config(YAML::Node root, std::string source, std::string prefix);
  YAML::Node Find(std::string_view key) const;  // undefined node when missing
  std::string FullKey(std::string_view key) const;
  [[noreturn]] void Fail(std::string_view key, const std::string& what) const;

  YAML::Node root_{YAML::NodeType::Map};
  std::string source_ = "<empty config>";
  std::string prefix_;
};

// FNV-1a, used wherever a stable hash of bytes is needed (layouts, configs).
uint64_t Fnv1a64(std::string_view bytes);

}  // namespace apprentice
