// The provenance record of a launch: valid JSON whatever the strings hold, every field present,
// the config resolved with its overrides; and the version string every binary prints.
#include "core/runtime/provenance.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>

#include "core/common/config.h"
#include "core/common/error.h"
#include "core/runtime/version.h"
#include "tests/common/subprocess.h"

namespace apprentice {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

fs::path TempDir() {
  fs::path dir = fs::temp_directory_path() / apprentice::testing::UniqueRunId("provenance");
  fs::create_directories(dir);
  return dir;
}

runtime::ProvenanceInput Input(const std::string& command) {
  runtime::ProvenanceInput input;
  input.config_source = "configs/test.yaml";
  input.config = Config::FromString(
      "run: {name: prov, seed: 3}\n"
      "task: {name: inverted-pendulum}\n"
      "learner: {batch_size: 32, lr: 0.001, gamma: 9.9e-1, use_demos: true, note: ~, tag: "
      "\"123\"}\n"
      "policy: {hidden: [64, 64]}\n",
      input.config_source);
  input.overrides = {"learner.batch_size=64", "replay.capacity=1000"};
  for (const auto& o : input.overrides) input.config.ApplyOverride(o);
  input.command = command;
  return input;
}

TEST(VersionTest, StringNamesVersionAndCommit) {
  const runtime::BuildInfo& b = runtime::Build();
  EXPECT_TRUE(std::regex_match(b.version, std::regex("[0-9]+\\.[0-9]+\\.[0-9]+"))) << b.version;
  EXPECT_TRUE(b.git_commit == "unknown" ||
              std::regex_match(b.git_commit, std::regex("[0-9a-f]{40}")))
      << b.git_commit;
  EXPECT_EQ(b.git_short, b.git_commit.substr(0, 7));
  const std::string expected =
      b.version + " (git " + b.git_short + (b.git_dirty ? ", dirty)" : ")");
  EXPECT_EQ(runtime::VersionString(), expected);
}

TEST(ProvenanceTest, ConfigScalarsKeepTheirTypes) {
  const Json c = runtime::ConfigToJson(Input("x").config);
  EXPECT_EQ(c["run"]["name"], "prov");
  EXPECT_EQ(c["run"]["seed"], 3);
  EXPECT_EQ(c["learner"]["batch_size"], 64);  // the override, not the file's 32
  EXPECT_TRUE(c["learner"]["batch_size"].is_number_integer());
  EXPECT_DOUBLE_EQ(c["learner"]["lr"].get<double>(), 0.001);
  EXPECT_DOUBLE_EQ(c["learner"]["gamma"].get<double>(), 0.99);
  EXPECT_EQ(c["learner"]["use_demos"], true);
  EXPECT_TRUE(c["learner"]["note"].is_null());
  EXPECT_EQ(c["policy"]["hidden"], Json::array({64, 64}));
  EXPECT_EQ(c["replay"]["capacity"], 1000);  // a section the override created
  EXPECT_EQ(runtime::ConfigToJson(Config()), Json::object());
}

TEST(ProvenanceTest, RecordIsValidJsonWithEveryField) {
  // Quotes, backslashes, control characters and UTF-8 in the command line survive as they are.
  const std::string command =
      "scripts/launch_cluster.sh --set 'run.note=\"a\\b\"'\t--name λ-run\n\x01end";
  const auto dir = TempDir();
  const std::string path = (dir / "provenance.json").string();
  runtime::WriteProvenance(path, runtime::MakeProvenance(Input(command)));

  std::ifstream in(path);
  const Json p = Json::parse(in);  // throws on invalid JSON
  EXPECT_EQ(p["format"], "apprentice-provenance/1");
  EXPECT_EQ(p["command"], command);
  EXPECT_EQ(p["project"]["name"], "apprentice");
  EXPECT_EQ(p["project"]["version"], runtime::Build().version);
  EXPECT_EQ(p["project"]["git_commit"], runtime::Build().git_commit);
  EXPECT_EQ(p["project"]["git_dirty"], runtime::Build().git_dirty);
  EXPECT_FALSE(p["project"]["build_type"].get<std::string>().empty());
  EXPECT_TRUE(
      std::regex_match(p["start_time"].get<std::string>(),
                       std::regex("[0-9]{4}-[0-9]{2}-[0-9]{2}T[0-9]{2}:[0-9]{2}:[0-9]{2}Z")));
  EXPECT_FALSE(p["working_directory"].get<std::string>().empty());

  const Json& host = p["host"];
  EXPECT_FALSE(host["hostname"].get<std::string>().empty());
  EXPECT_FALSE(host["os"].get<std::string>().empty());
  EXPECT_FALSE(host["cpu_model"].get<std::string>().empty());
  EXPECT_GE(host["cores"].get<int>(), 1);
  EXPECT_GE(host["cores_available"].get<int>(), 1);
  EXPECT_LE(host["cores_available"].get<int>(), host["cores"].get<int>());
  EXPECT_GT(host["memory_bytes"].get<int64_t>(), 0);

  const Json& blas = p["blas"];
  EXPECT_NE(blas["library"], "unknown");
  if (blas["vendor"] == "OpenBLAS") {
    EXPECT_EQ(blas["config"].get<std::string>().rfind("OpenBLAS", 0), 0u) << blas["config"];
    EXPECT_FALSE(blas["core"].get<std::string>().empty());
  }

  const Json& libs = p["libraries"];
  for (const char* name : {"mujoco", "opencv", "hdf5"}) {
    EXPECT_FALSE(libs[name]["compiled"].get<std::string>().empty()) << name;
    EXPECT_FALSE(libs[name]["loaded"].get<std::string>().empty()) << name;
  }
  for (const char* name : {"cyclonedds", "eigen", "yaml-cpp", "spdlog", "fmt", "nlohmann-json"})
    EXPECT_TRUE(std::regex_search(libs[name].get<std::string>(), std::regex("^[0-9]+\\.[0-9]+")))
        << name << " " << libs[name];
  EXPECT_TRUE(p["environment"].is_object());

  EXPECT_EQ(p["config_source"], "configs/test.yaml");
  EXPECT_EQ(p["overrides"], Json::array({"learner.batch_size=64", "replay.capacity=1000"}));
  EXPECT_EQ(p["config"]["learner"]["batch_size"], 64);
  EXPECT_TRUE(std::regex_match(p["config_hash"].get<std::string>(), std::regex("[0-9a-f]{16}")));

  // The keys keep the documented order (the file reads top-down: what, when, how, where, config).
  std::ifstream again(path);
  const auto ordered = nlohmann::ordered_json::parse(again);
  std::vector<std::string> keys;
  for (const auto& item : ordered.items()) keys.push_back(item.key());
  EXPECT_EQ(keys, (std::vector<std::string>{"format", "project", "start_time", "command",
                                            "working_directory", "host", "blas", "libraries",
                                            "environment", "config_source", "overrides",
                                            "config_hash", "config"}));
}

TEST(ProvenanceTest, InvalidUtf8IsReplacedNotFatal) {
  const auto dir = TempDir();
  const std::string path = (dir / "p.json").string();
  runtime::WriteProvenance(path, runtime::MakeProvenance(Input("bad \xff\xfe bytes")));
  std::ifstream in(path);
  const Json p = Json::parse(in);
  EXPECT_EQ(p["command"].get<std::string>().rfind("bad ", 0), 0u);
}

TEST(ProvenanceTest, UnwritablePathIsAnIoError) {
  const auto dir = TempDir();
  std::ofstream(dir / "file") << "x";
  try {
    runtime::WriteProvenance((dir / "file" / "p.json").string(),
                             runtime::MakeProvenance(Input("x")));
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kIo);
    EXPECT_NE(std::string(e.what()).find("p.json"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace apprentice
