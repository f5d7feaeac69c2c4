#include "core/runtime/provenance.h"

#include <dds/version.h>
#include <dlfcn.h>
#include <fmt/core.h>
#include <hdf5.h>
#include <mujoco/mujoco.h>
#include <sched.h>
#include <spdlog/version.h>
#include <sys/utsname.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <charconv>
#include <chrono>
#include <climits>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <opencv2/core/utility.hpp>
#include <opencv2/core/version.hpp>
#include <regex>

#include "core/common/checksummed_file.h"
#include "core/runtime/version.h"

namespace apprentice::runtime {
namespace {

using Json = nlohmann::ordered_json;

// YAML 1.2 core schema: which plain scalars are not strings.
Json TypedScalar(const std::string& s) {
  static const std::regex null_re("~|null|Null|NULL");
  static const std::regex bool_re("true|True|TRUE|false|False|FALSE");
  static const std::regex int_re("[-+]?[0-9]+");
  static const std::regex float_re("[-+]?(\\.[0-9]+|[0-9]+(\\.[0-9]*)?)([eE][-+]?[0-9]+)?");
  if (s.empty() || std::regex_match(s, null_re)) return nullptr;
  if (std::regex_match(s, bool_re)) return s[0] == 't' || s[0] == 'T';
  if (std::regex_match(s, int_re)) {
    const char* begin = s.data() + (s[0] == '+' ? 1 : 0);
    int64_t i = 0;
    if (std::from_chars(begin, s.data() + s.size(), i).ec == std::errc()) return i;
    uint64_t u = 0;
    if (std::from_chars(begin, s.data() + s.size(), u).ec == std::errc()) return u;
    return s;  // too large for JSON integers: kept exact as text
  }
  if (std::regex_match(s, float_re)) return std::strtod(s.c_str(), nullptr);
  return s;  // .inf and .nan included: JSON has no such numbers
}

Json NodeToJson(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Map: {
      Json out = Json::object();
      for (const auto& kv : node) out[kv.first.as<std::string>()] = NodeToJson(kv.second);
      return out;
    }
    case YAML::NodeType::Sequence: {
      Json out = Json::array();
      for (const auto& item : node) out.push_back(NodeToJson(item));
      return out;
    }
    case YAML::NodeType::Scalar:
      return node.Tag() == "!" ? Json(node.Scalar()) : TypedScalar(node.Scalar());  // "!": quoted
    default:
      return nullptr;
  }
}

std::string UtcNow() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&now, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return text;
}

std::string CpuModel() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) != 0) continue;
    const auto colon = line.find(':');
    if (colon == std::string::npos) break;
    const auto begin = line.find_first_not_of(" \t", colon + 1);
    return begin == std::string::npos ? "unknown" : line.substr(begin);
  }
  return "unknown";
}

Json HostInfo() {
  Json host;
  char name[HOST_NAME_MAX + 1] = {};
  host["hostname"] = gethostname(name, sizeof name - 1) == 0 ? std::string(name) : "unknown";
  utsname u{};
  host["os"] =
      uname(&u) == 0 ? fmt::format("{} {} {}", u.sysname, u.release, u.machine) : "unknown";
  host["cpu_model"] = CpuModel();
  const long online = sysconf(_SC_NPROCESSORS_ONLN);
  host["cores"] = online;
  cpu_set_t set;
  CPU_ZERO(&set);
  // What nproc prints and the launcher spreads its actors over.
  host["cores_available"] =
      sched_getaffinity(0, sizeof set, &set) == 0 ? static_cast<long>(CPU_COUNT(&set)) : online;
  host["memory_bytes"] = static_cast<int64_t>(sysconf(_SC_PHYS_PAGES)) * sysconf(_SC_PAGESIZE);
  return host;
}

Json LibraryVersions() {
  Json libs;
  libs["mujoco"] = {{"compiled", fmt::format("{}", mjVERSION_HEADER)},
                    {"loaded", mj_versionString()}};
  libs["cyclonedds"] = DDS_VERSION;
  libs["eigen"] =
      fmt::format("{}.{}.{}", EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION);
  libs["opencv"] = {{"compiled", CV_VERSION}, {"loaded", cv::getVersionString()}};
  unsigned major = 0, minor = 0, release = 0;
  const std::string hdf5_loaded = H5get_libversion(&major, &minor, &release) >= 0
                                      ? fmt::format("{}.{}.{}", major, minor, release)
                                      : "unknown";
  libs["hdf5"] = {
      {"compiled", fmt::format("{}.{}.{}", H5_VERS_MAJOR, H5_VERS_MINOR, H5_VERS_RELEASE)},
      {"loaded", hdf5_loaded}};
  libs["yaml-cpp"] =
      std::string(APPRENTICE_YAML_CPP_VERSION).empty() ? "unknown" : APPRENTICE_YAML_CPP_VERSION;
  libs["spdlog"] = fmt::format("{}.{}.{}", SPDLOG_VER_MAJOR, SPDLOG_VER_MINOR, SPDLOG_VER_PATCH);
  libs["fmt"] =
      fmt::format("{}.{}.{}", FMT_VERSION / 10000, FMT_VERSION / 100 % 100, FMT_VERSION % 100);
  libs["nlohmann-json"] = fmt::format("{}.{}.{}", NLOHMANN_JSON_VERSION_MAJOR,
                                      NLOHMANN_JSON_VERSION_MINOR, NLOHMANN_JSON_VERSION_PATCH);
  return libs;
}

// The variables that change what a run does or where its traffic goes.
Json Environment() {
  Json env = Json::object();
  for (const char* name : {"CYCLONEDDS_URI", "APPRENTICE_DDS_SECURITY", "APPRENTICE_DDS_IDENTITY",
                           "OPENBLAS_NUM_THREADS", "OPENBLAS_CORETYPE", "OMP_NUM_THREADS",
                           "LD_LIBRARY_PATH", "MUJOCO_GL"})
    if (const char* value = std::getenv(name)) env[name] = value;
  return env;
}

}  // namespace

Json BlasInfo() {
  Json blas;
  // The sgemm_ that Eigen's calls resolve to; a process that has not loaded a BLAS (this one,
  // linked with --as-needed) loads the library it was linked against to ask it.
  void* handle = nullptr;
  void* sgemm = dlsym(RTLD_DEFAULT, "sgemm_");
  if (sgemm == nullptr &&
      (handle = dlopen(APPRENTICE_BLAS_LIBRARY, RTLD_LAZY | RTLD_LOCAL)) != nullptr)
    sgemm = dlsym(handle, "sgemm_");
  const auto lookup = [&](const char* symbol) {
    return handle != nullptr ? dlsym(handle, symbol) : dlsym(RTLD_DEFAULT, symbol);
  };
  Dl_info info{};
  if (sgemm != nullptr && dladdr(sgemm, &info) != 0 && info.dli_fname != nullptr) {
    blas["library"] = info.dli_fname;
    char resolved[PATH_MAX];
    blas["library_file"] =
        realpath(info.dli_fname, resolved) != nullptr ? resolved : info.dli_fname;
  } else {
    blas["library"] = "unknown";
  }
  blas["linked_against"] = APPRENTICE_BLAS_LIBRARY;
  using GetText = char* (*)();
  using GetInt = int (*)();
  const auto config = reinterpret_cast<GetText>(lookup("openblas_get_config"));
  const auto core = reinterpret_cast<GetText>(lookup("openblas_get_corename"));
  const auto parallel = reinterpret_cast<GetInt>(lookup("openblas_get_parallel"));
  if (config != nullptr) {
    blas["vendor"] = "OpenBLAS";
    blas["config"] = config();
    blas["core"] = core != nullptr ? core() : "unknown";
    if (parallel != nullptr) {
      const int p = parallel();
      blas["threading"] = p == 0   ? "sequential"
                          : p == 1 ? "pthreads"
                          : p == 2 ? "openmp"
                                   : "unknown";
    }
  } else {
    blas["vendor"] = "unknown (no openblas_get_config)";
  }
  return blas;
}

Json ConfigToJson(const Config& config) {
  const YAML::Node root = YAML::Load(config.ToYaml());
  return root.IsMap() ? NodeToJson(root) : Json::object();
}

Json MakeProvenance(const ProvenanceInput& input) {
  const BuildInfo& build = Build();
  Json record;
  record["format"] = "apprentice-provenance/1";
  record["project"] = {{"name", "apprentice"},
                       {"version", build.version},
                       {"git_commit", build.git_commit},
                       {"git_dirty", build.git_dirty},
                       {"build_type", build.build_type},
                       {"compiler", build.compiler},
                       {"march", build.march}};
  record["start_time"] = UtcNow();
  record["command"] = input.command;
  char cwd[PATH_MAX];
  record["working_directory"] = getcwd(cwd, sizeof cwd) != nullptr ? cwd : "unknown";
  record["host"] = HostInfo();
  record["blas"] = BlasInfo();
  record["libraries"] = LibraryVersions();
  record["environment"] = Environment();
  record["config_source"] = input.config_source;
  record["overrides"] = input.overrides;
  record["config_hash"] = fmt::format("{:016x}", input.config.Hash());
  record["config"] = ConfigToJson(input.config);
  return record;
}

void WriteProvenance(const std::string& path, const Json& record) {
  const std::string text =
      record.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
  WriteFileAtomically(path, {text});
}

}  // namespace apprentice::runtime
