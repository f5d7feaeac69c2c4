// Experiment configuration: a YAML document with dotted-key access and command-line overrides.
// Every error names the source file and the field, e.g.
//   "configs/hopper.yaml: field 'replay.capacity': expected an integer, got 'lots'".
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace apprentice {

// What a settings reader declares about a key it reads: a one-line doc and an optional range.
// Get() checks the range ("must be >= 1, got -64") and records the declaration, so the schema a
// process prints with --describe-config is exactly what its readers read.
struct KeyDoc {
  std::string_view doc;
  std::optional<double> min;
  std::optional<double> max;
};

// One key a reader asked for: full dotted name, type, default as text ("" when required).
struct KeySpec {
  std::string key;
  std::string type;
  std::string default_value;
  bool required = false;
  std::optional<double> min;
  std::optional<double> max;
  std::string doc;
};

// Every key looked up through a Config and its copies and sections (they share one log), so a
// process can reject the fields no reader consumed: a typo must not fall back to a default.
class KeyLog {
 public:
  void Record(const KeySpec& spec);
  void Probe(const std::string& key);  // Has(): the key counts as read, nothing declared
  bool WasRead(const std::string& key) const;
  std::vector<KeySpec> Specs() const;  // sorted by key; probes without a declaration left out
  std::vector<std::string> Keys() const;

 private:
  mutable std::mutex mutex_;
  std::map<std::string, KeySpec> specs_;
  std::map<std::string, bool> read_;
};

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
  template <typename T>
  T Get(std::string_view key, KeyDoc doc) const;
  // Optional field: the fallback when missing; still throws when present but of the wrong type.
  template <typename T>
  T Get(std::string_view key, const T& fallback) const;
  template <typename T>
  T Get(std::string_view key, const T& fallback, KeyDoc doc) const;

  // A sub-section as its own Config (same source, key prefix kept for error messages).
  Config Section(std::string_view key) const;
  std::string ToYaml() const;
  const std::string& source() const { return source_; }
  // Stable 64-bit hash of the YAML text, for the run config topic.
  uint64_t Hash() const;

  // The keys read so far through this config, its copies and its sections.
  const KeyLog& key_log() const { return *log_; }
  // A deep copy with a log of its own (to ask what another reader would read).
  Config Detached() const;
  // Leaf fields (scalars, lists, empty mappings) of the top-level sections named, as full
  // dotted keys; "" names the top-level keys themselves.
  std::vector<std::string> LeafKeys(const std::vector<std::string>& sections) const;
  std::vector<std::string> TopLevelKeys() const;

 private:
  Config(YAML::Node root, std::string source, std::string prefix);
  YAML::Node Find(std::string_view key) const;  // undefined node when missing
  std::string FullKey(std::string_view key) const;
  [[noreturn]] void Fail(std::string_view key, const std::string& what) const;
  template <typename T>
  T Read(std::string_view key, const T* fallback, const KeyDoc* doc) const;

  YAML::Node root_{YAML::NodeType::Map};
  std::shared_ptr<KeyLog> log_ = std::make_shared<KeyLog>();
  std::string source_ = "<empty config>";
  std::string prefix_;
};

// Levenshtein distance, for "did you mean" suggestions.
size_t EditDistance(std::string_view a, std::string_view b);

// FNV-1a, used wherever a stable hash of bytes is needed (layouts, configs).
uint64_t Fnv1a64(std::string_view bytes);

}  // namespace apprentice
