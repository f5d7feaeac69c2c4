#include "core/common/config.h"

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
  if constexpr (std::is_same_v<T, bool>) return "a boolean";
  else if constexpr (std::is_integral_v<T>) return "an integer";
  else if constexpr (std::is_floating_point_v<T>) return "a number";
  else if constexpr (std::is_same_v<T, std::string>) return "a string";
  else return "a list";
}

}  // namespace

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
    YAML::Node child = node[part];
    if (!child.IsDefined()) return YAML::Node(YAML::NodeType::Undefined);
    node.reset(child);
  }
  return node;
}

bool Config::Has(std::string_view key) const {
  YAML::Node n = Find(key);
  return n.IsDefined() && !n.IsNull();
}

template <typename T>
T Config::Get(std::string_view key) const {
  YAML::Node n = Find(key);
  if (!n.IsDefined() || n.IsNull()) Fail(key, "missing (required)");
  try {
    if constexpr (std::is_integral_v<T> && !std::is_same_v<T, bool>) {
      // yaml-cpp would accept 1.5 as an int via truncation in some versions; be strict.
      const std::string text = n.as<std::string>();
      if (text.find_first_of(".eE") != std::string::npos && text.find("0x") == std::string::npos)
        Fail(key, std::string("expected ") + TypeName<T>() + ", got '" + text + "'");
    }
    return n.as<T>();
  } catch (const YAML::Exception&) {
    std::string got = n.IsScalar() ? "'" + n.Scalar() + "'" : (n.IsSequence() ? "a list" : "a mapping");
    Fail(key, std::string("expected ") + TypeName<T>() + ", got " + got);
  }
}

template <typename T>
T Config::Get(std::string_view key, const T& fallback) const {
  if (!Has(key)) return fallback;
  return Get<T>(key);
}

Config Config::Section(std::string_view key) const {
  YAML::Node n = Find(key);
  if (!n.IsDefined() || n.IsNull()) return Config(YAML::Node(YAML::NodeType::Map), source_, FullKey(key));
  if (!n.IsMap()) Fail(key, "expected a mapping (section)");
  return Config(n, source_, FullKey(key));
}

void Config::ApplyOverride(std::string_view assignment) {
  const size_t eq = assignment.find('=');
  if (eq == std::string_view::npos || eq == 0)
    throw Error(ErrorCode::kConfig, "override '" + std::string(assignment) + "': expected key=value");
  const std::string key(assignment.substr(0, eq));
  YAML::Node value;
  try {
    value = YAML::Load(std::string(assignment.substr(eq + 1)));
  } catch (const YAML::Exception& e) {
    throw Error(ErrorCode::kConfig, "override '" + std::string(assignment) + "': " + e.what());
  }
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
template bool Config::Get<bool>(std::string_view, const bool&) const;
template int Config::Get<int>(std::string_view, const int&) const;
template unsigned Config::Get<unsigned>(std::string_view, const unsigned&) const;
template int64_t Config::Get<int64_t>(std::string_view, const int64_t&) const;
template uint64_t Config::Get<uint64_t>(std::string_view, const uint64_t&) const;
template float Config::Get<float>(std::string_view, const float&) const;
template double Config::Get<double>(std::string_view, const double&) const;
template std::string Config::Get<std::string>(std::string_view, const std::string&) const;
template std::vector<int> Config::Get<std::vector<int>>(std::string_view, const std::vector<int>&) const;
template std::vector<double> Config::Get<std::vector<double>>(std::string_view,
                                                               const std::vector<double>&) const;
template std::vector<std::string> Config::Get<std::vector<std::string>>(
    std::string_view, const std::vector<std::string>&) const;

}  // namespace apprentice
