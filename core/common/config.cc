#include "core/common/config.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "core/common/error.h"

namespace apprentice {
namespace {

std::vector<std::string> SplitKey(std::string_view key) {
  std::vector<std::string> parts;
  size_t start = 0;
  while (start <= key.size()) {
    size_t dot = key.find('.', start);
    if (dot == std::string_view::npos) dot = key.size();
    parts.emplace_back(key.substr(start, dot - start));
    start = dot + 1;
  }
  return parts;
}

template <typename T>
const char* TypeName() {
  if constexpr (std::is_same_v<T, bool>)
    return "a boolean";
  else if constexpr (std::is_integral_v<T>)
    return "an integer";
  else if constexpr (std::is_floating_point_v<T>)
    return "a number";
  else if constexpr (std::is_same_v<T, std::string>)
    return "a string";
  else
    return "a list";
}

template <typename T>
std::string DefaultText(const T& value) {
  if constexpr (std::is_same_v<T, bool>) {
    return value ? "true" : "false";
  } else if constexpr (std::is_same_v<T, std::string>) {
    return value.empty() ? "\"\"" : value;
  } else if constexpr (std::is_arithmetic_v<T>) {
    std::ostringstream out;
    out << value;
    return out.str();
  } else {
    std::string text = "[";
    for (size_t i = 0; i < value.size(); ++i) text += (i ? ", " : "") + DefaultText(value[i]);
    return text + "]";
  }
}

std::string NumberText(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

void CollectLeaves(const YAML::Node& node, const std::string& prefix,
                   std::vector<std::string>& out) {
  if (node.IsMap() && node.size() > 0) {
    for (const auto& kv : node) {
      if (!kv.second.IsDefined()) continue;
      const std::string name = kv.first.as<std::string>();
      CollectLeaves(kv.second, prefix.empty() ? name : prefix + "." + name, out);
    }
    return;
  }
  out.push_back(prefix);
}

// Every reader of a config walks it by key name: a mapping key that is not a scalar (YAML allows
// "? [a, b]: 1") cannot name a field, and aliases can make the tree arbitrarily deep or, nested,
// expand a small text into billions of nodes (each walk, ToYaml and the run config topic would
// pay for them). All are rejected when the text is loaded, not met as a crash or a hang later.
constexpr int kMaxConfigDepth = 64;
constexpr size_t kMaxConfigNodes = size_t{1} << 20;

void CheckStructure(const YAML::Node& node, const std::string& where, int depth, size_t& nodes) {
  if (++nodes > kMaxConfigNodes) {
    throw Error(ErrorCode::kConfig, where + ": more than " + std::to_string(kMaxConfigNodes) +
                                        " values (counting what aliases repeat)");
  }
  if (depth > kMaxConfigDepth) {
    throw Error(ErrorCode::kConfig,
                where + ": nested deeper than " + std::to_string(kMaxConfigDepth) + " levels");
  }
  if (node.IsMap()) {
    for (const auto& kv : node) {
      if (!kv.first.IsScalar())
        throw Error(ErrorCode::kConfig, where + ": a mapping key must be a scalar");
      CheckStructure(kv.second, where, depth + 1, nodes);
    }
  } else if (node.IsSequence()) {
    for (const auto& item : node) CheckStructure(item, where, depth + 1, nodes);
  }
}

}  // namespace

void KeyLog::Record(const KeySpec& spec) {
  std::lock_guard<std::mutex> lock(mutex_);
  read_[spec.key] = true;
  auto it = specs_.find(spec.key);
  if (it == specs_.end()) {
    specs_.emplace(spec.key, spec);
  } else if (it->second.doc.empty() && !spec.doc.empty()) {
    it->second = spec;  // the declaration with a doc wins
  }
}

void KeyLog::Probe(const std::string& key) {
  std::lock_guard<std::mutex> lock(mutex_);
  read_[key] = true;
}

bool KeyLog::WasRead(const std::string& key) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return read_.count(key) > 0;
}

std::vector<KeySpec> KeyLog::Specs() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<KeySpec> out;
  for (const auto& [key, spec] : specs_) out.push_back(spec);
  return out;
}

std::vector<std::string> KeyLog::Keys() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<std::string> out;
  for (const auto& [key, read] : read_) out.push_back(key);
  return out;
}

size_t EditDistance(std::string_view a, std::string_view b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

uint64_t Fnv1a64(std::string_view bytes) {
  uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  return h;
}

Config::Config(YAML::Node root, std::string source, std::string prefix)
    : root_(std::move(root)), source_(std::move(source)), prefix_(std::move(prefix)) {}

Config Config::Detached() const {
  Config copy(YAML::Clone(root_), source_, prefix_);
  return copy;  // a fresh log
}

std::vector<std::string> Config::TopLevelKeys() const {
  std::vector<std::string> out;
  for (const auto& kv : root_) out.push_back(kv.first.as<std::string>());
  return out;
}

std::vector<std::string> Config::LeafKeys(const std::vector<std::string>& sections) const {
  std::vector<std::string> out;
  for (const std::string& section : sections) {
    YAML::Node n = Find(section);
    if (!n.IsDefined()) continue;
    CollectLeaves(n, FullKey(section), out);
  }
  return out;
}

Config Config::LoadFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(ErrorCode::kConfig, path + ": cannot open config file");
  std::stringstream text;
  text << in.rdbuf();
  return FromString(text.str(), path);
}

Config Config::FromString(std::string_view yaml, std::string source) {
  YAML::Node root;
  try {
    root = YAML::Load(std::string(yaml));
  } catch (const YAML::Exception& e) {
    throw Error(ErrorCode::kConfig, source + ": not valid YAML: " + e.what());
  }
  if (root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  if (!root.IsMap()) throw Error(ErrorCode::kConfig, source + ": the top level must be a mapping");
  size_t nodes = 0;
  CheckStructure(root, source, 0, nodes);
  return Config(root, std::move(source), "");
}

std::string Config::FullKey(std::string_view key) const {
  return prefix_.empty() ? std::string(key) : prefix_ + "." + std::string(key);
}

void Config::Fail(std::string_view key, const std::string& what) const {
  throw Error(ErrorCode::kConfig, source_ + ": field '" + FullKey(key) + "': " + what);
}

YAML::Node Config::Find(std::string_view key) const {
  // YAML::Node's operator[] on a const node does not insert; clone-free walk.
  YAML::Node node = root_;
  for (const auto& part : SplitKey(key)) {
    if (!node.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
    const YAML::Node& walk = node;  // const operator[] never adds a (zombie) entry to the map
    YAML::Node child = walk[part];
    if (!child.IsDefined()) return YAML::Node(YAML::NodeType::Undefined);
    node.reset(child);
  }
  return node;
}

bool Config::Has(std::string_view key) const {
  YAML::Node n = Find(key);
  log_->Probe(FullKey(key));
  return n.IsDefined() && !n.IsNull();
}

template <typename T>
T Config::Read(std::string_view key, const T* fallback, const KeyDoc* doc) const {
  KeySpec spec;
  spec.key = FullKey(key);
  spec.type = std::string(TypeName<T>()).substr(std::string(TypeName<T>()).find(' ') + 1);
  if constexpr (std::is_unsigned_v<T> && !std::is_same_v<T, bool>)
    spec.type = "non-negative integer";
  spec.required = fallback == nullptr;
  if (fallback != nullptr) spec.default_value = DefaultText(*fallback);
  if (doc != nullptr) {
    spec.doc = std::string(doc->doc);
    spec.min = doc->min;
    spec.max = doc->max;
  }
  log_->Record(spec);

  YAML::Node n = Find(key);
  if (!n.IsDefined() || n.IsNull()) {
    if (fallback != nullptr) return *fallback;
    Fail(key, "missing (required)");
  }
  T value{};
  try {
    if constexpr (std::is_integral_v<T> && !std::is_same_v<T, bool>) {
      // yaml-cpp would accept 1.5 as an int via truncation in some versions; be strict.
      const std::string text = n.as<std::string>();
      if (text.find_first_of(".eE") != std::string::npos && text.find("0x") == std::string::npos)
        Fail(key, std::string("expected ") + TypeName<T>() + ", got '" + text + "'");
      if (std::is_unsigned_v<T> && !text.empty() && text[0] == '-')
        Fail(key, "must be >= 0, got " + text);
    }
    value = n.as<T>();
  } catch (const YAML::Exception&) {
    std::string got =
        n.IsScalar() ? "'" + n.Scalar() + "'" : (n.IsSequence() ? "a list" : "a mapping");
    Fail(key, std::string("expected ") + TypeName<T>() + ", got " + got);
  }
  if constexpr (std::is_arithmetic_v<T> && !std::is_same_v<T, bool>) {
    const double v = static_cast<double>(value);
    if constexpr (std::is_floating_point_v<T>) {
      if (!std::isfinite(v)) Fail(key, "must be a finite number, got " + n.Scalar());
    }
    if (spec.min && v < *spec.min)
      Fail(key, "must be >= " + NumberText(*spec.min) + ", got " + n.Scalar());
    if (spec.max && v > *spec.max)
      Fail(key, "must be <= " + NumberText(*spec.max) + ", got " + n.Scalar());
  }
  return value;
}

template <typename T>
T Config::Get(std::string_view key) const {
  return Read<T>(key, nullptr, nullptr);
}

template <typename T>
T Config::Get(std::string_view key, KeyDoc doc) const {
  return Read<T>(key, nullptr, &doc);
}

template <typename T>
T Config::Get(std::string_view key, const T& fallback) const {
  return Read<T>(key, &fallback, nullptr);
}

template <typename T>
T Config::Get(std::string_view key, const T& fallback, KeyDoc doc) const {
  return Read<T>(key, &fallback, &doc);
}

Config Config::Section(std::string_view key) const {
  YAML::Node n = Find(key);
  Config section(YAML::Node(YAML::NodeType::Map), source_, FullKey(key));
  section.log_ = log_;
  if (!n.IsDefined() || n.IsNull()) return section;
  if (!n.IsMap()) Fail(key, "expected a mapping (section)");
  section.root_ = n;
  return section;
}

void Config::ApplyOverride(std::string_view assignment) {
  const size_t eq = assignment.find('=');
  if (eq == std::string_view::npos || eq == 0)
    throw Error(ErrorCode::kConfig,
                "override '" + std::string(assignment) + "': expected key=value");
  const std::string key(assignment.substr(0, eq));
  YAML::Node value;
  try {
    value = YAML::Load(std::string(assignment.substr(eq + 1)));
  } catch (const YAML::Exception& e) {
    throw Error(ErrorCode::kConfig, "override '" + std::string(assignment) + "': " + e.what());
  }
  size_t nodes = 0;
  CheckStructure(value, "override '" + std::string(assignment) + "'", 0, nodes);
  const auto parts = SplitKey(key);
  YAML::Node node = root_;
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    YAML::Node child = node[parts[i]];
    if (!child.IsDefined() || child.IsNull()) {
      node[parts[i]] = YAML::Node(YAML::NodeType::Map);
      child = node[parts[i]];
    } else if (!child.IsMap()) {
      throw Error(ErrorCode::kConfig, "override '" + std::string(assignment) + "': '" + parts[i] +
                                          "' is not a section");
    }
    node.reset(child);
  }
  node[parts.back()] = value;
}

std::string Config::ToYaml() const {
  YAML::Emitter out;
  out << root_;
  return out.c_str();
}

uint64_t Config::Hash() const { return Fnv1a64(ToYaml()); }

// clang-format off
template bool Config::Get<bool>(std::string_view) const;
template int Config::Get<int>(std::string_view) const;
template unsigned Config::Get<unsigned>(std::string_view) const;
template int64_t Config::Get<int64_t>(std::string_view) const;
template uint64_t Config::Get<uint64_t>(std::string_view) const;
template float Config::Get<float>(std::string_view) const;
template double Config::Get<double>(std::string_view) const;
template std::string Config::Get<std::string>(std::string_view) const;
template std::vector<int> Config::Get<std::vector<int>>(std::string_view) const;
template std::vector<double> Config::Get<std::vector<double>>(std::string_view) const;
template std::vector<std::string> Config::Get<std::vector<std::string>>(std::string_view) const;
template bool Config::Get<bool>(std::string_view, KeyDoc) const;
template int Config::Get<int>(std::string_view, KeyDoc) const;
template unsigned Config::Get<unsigned>(std::string_view, KeyDoc) const;
template int64_t Config::Get<int64_t>(std::string_view, KeyDoc) const;
template uint64_t Config::Get<uint64_t>(std::string_view, KeyDoc) const;
template float Config::Get<float>(std::string_view, KeyDoc) const;
template double Config::Get<double>(std::string_view, KeyDoc) const;
template std::string Config::Get<std::string>(std::string_view, KeyDoc) const;
template std::vector<int> Config::Get<std::vector<int>>(std::string_view, KeyDoc) const;
template std::vector<double> Config::Get<std::vector<double>>(std::string_view, KeyDoc) const;
template std::vector<std::string> Config::Get<std::vector<std::string>>(std::string_view, KeyDoc) const;
template bool Config::Get<bool>(std::string_view, const bool&) const;
template int Config::Get<int>(std::string_view, const int&) const;
template unsigned Config::Get<unsigned>(std::string_view, const unsigned&) const;
template int64_t Config::Get<int64_t>(std::string_view, const int64_t&) const;
template uint64_t Config::Get<uint64_t>(std::string_view, const uint64_t&) const;
template float Config::Get<float>(std::string_view, const float&) const;
template double Config::Get<double>(std::string_view, const double&) const;
template std::string Config::Get<std::string>(std::string_view, const std::string&) const;
template std::vector<int> Config::Get<std::vector<int>>(std::string_view, const std::vector<int>&) const;
template std::vector<double> Config::Get<std::vector<double>>(std::string_view, const std::vector<double>&) const;
template std::vector<std::string> Config::Get<std::vector<std::string>>(std::string_view, const std::vector<std::string>&) const;
template bool Config::Get<bool>(std::string_view, const bool&, KeyDoc) const;
template int Config::Get<int>(std::string_view, const int&, KeyDoc) const;
template unsigned Config::Get<unsigned>(std::string_view, const unsigned&, KeyDoc) const;
template int64_t Config::Get<int64_t>(std::string_view, const int64_t&, KeyDoc) const;
template uint64_t Config::Get<uint64_t>(std::string_view, const uint64_t&, KeyDoc) const;
template float Config::Get<float>(std::string_view, const float&, KeyDoc) const;
template double Config::Get<double>(std::string_view, const double&, KeyDoc) const;
template std::string Config::Get<std::string>(std::string_view, const std::string&, KeyDoc) const;
template std::vector<int> Config::Get<std::vector<int>>(std::string_view, const std::vector<int>&, KeyDoc) const;
template std::vector<double> Config::Get<std::vector<double>>(std::string_view, const std::vector<double>&, KeyDoc) const;
template std::vector<std::string> Config::Get<std::vector<std::string>>(std::string_view, const std::vector<std::string>&, KeyDoc) const;
// clang-format on

}  // namespace apprentice
