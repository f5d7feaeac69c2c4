// A user's model that lacks what a task needs fails with an error naming the missing element;
// a good user model replaces the embedded one.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/common/error.h"
#include "core/envs/registry.h"
#include "tests/envs/env_test_util.h"

namespace apprentice::envs {
namespace {

using testing::EmbeddedXml;
using testing::Replace;

// Writes xml to a temporary file and makes task from it.
class ModelFile {
 public:
  explicit ModelFile(const std::string& xml)
      : path_(std::filesystem::temp_directory_path() /
              ("apprentice_envs_" +
               std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
               ::testing::UnitTest::GetInstance()->current_test_info()->name() + "_" +
               std::to_string(counter_++) + ".xml")) {
    std::ofstream(path_) << xml;
  }
  ~ModelFile() { std::filesystem::remove(path_); }
  Config config() const { return testing::YamlConfig("model_path: " + path_.string()); }
  std::string path() const { return path_.string(); }

 private:
  static inline int counter_ = 0;
  std::filesystem::path path_;
};

// The kModel error message of making task with config, or "" when it succeeds.
std::string ModelError(const std::string& task, const Config& config) {
  try {
    MakeEnv(task, config);
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kModel) << e.what();
    return e.what();
  }
  return "";
}

TEST(ModelErrorsTest, MissingJointIsNamed) {
  ModelFile file(Replace(Replace(EmbeddedXml("hopper"), "name=\"foot_joint\"", "name=\"ankle\""),
                         "joint=\"foot_joint\"", "joint=\"ankle\""));
  const std::string error = ModelError("hopper", file.config());
  EXPECT_NE(error.find("joint 'foot_joint'"), std::string::npos) << error;
  EXPECT_NE(error.find(file.path()), std::string::npos) << error;
  EXPECT_NE(error.find("hopper"), std::string::npos) << error;
}

TEST(ModelErrorsTest, MissingBodyIsNamed) {
  ModelFile file(Replace(EmbeddedXml("reacher"), "body name=\"fingertip\"", "body name=\"tip\""));
  const std::string error = ModelError("reacher-sparse1", file.config());
  EXPECT_NE(error.find("body 'fingertip'"), std::string::npos) << error;
}

TEST(ModelErrorsTest, MissingSiteIsNamed) {
  ModelFile file(
      Replace(EmbeddedXml("inverted_double_pendulum"), "site name=\"tip\"", "site name=\"end\""));
  const std::string error = ModelError("inverted-double-pendulum", file.config());
  EXPECT_NE(error.find("site 'tip'"), std::string::npos) << error;
}

TEST(ModelErrorsTest, WrongActuatorCountIsReported) {
  ModelFile file(Replace(EmbeddedXml("hopper"),
                         "<motor name=\"foot\" joint=\"foot_joint\" gear=\"200\"/>", ""));
  const std::string error = ModelError("hopper", file.config());
  EXPECT_NE(error.find("2 actuators"), std::string::npos) << error;
}

TEST(ModelErrorsTest, MissingFileAndBrokenXmlAreReported) {
  const std::string missing =
      ModelError("walker2d", testing::YamlConfig("model_path: /nonexistent/walker.xml"));
  EXPECT_NE(missing.find("/nonexistent/walker.xml"), std::string::npos) << missing;
  ModelFile broken("<mujoco><worldbody><body></mujoco>");
  EXPECT_NE(ModelError("walker2d", broken.config()).find(broken.path()), std::string::npos);
}

TEST(ModelErrorsTest, UserModelReplacesTheEmbeddedOne) {
  // A heavier foot gear is still a Hopper: it loads, and the override is really used.
  ModelFile file(Replace(EmbeddedXml("hopper"), "joint=\"foot_joint\" gear=\"200\"",
                         "joint=\"foot_joint\" gear=\"50\""));
  auto env = MakeEnv("hopper", file.config());
  const auto& mujoco = dynamic_cast<const MujocoEnv&>(*env);
  EXPECT_EQ(mujoco.model_label(), file.path());
  EXPECT_EQ(mujoco.model()->actuator_gear[2 * 6], 50.0);
  // Extra elements the task does not need are fine: obs still come from the named joints.
  ModelFile extra(Replace(
      EmbeddedXml("hopper"), "<worldbody>",
      "<worldbody><body name=\"box\" pos=\"2 0 0.5\"><joint name=\"spin\" "
      "type=\"hinge\" limited=\"false\"/><geom type=\"box\" size=\"0.1 0.1 0.1\"/></body>"));
  EXPECT_EQ(ModelError("hopper", extra.config()), "");
}

TEST(ModelErrorsTest, EveryEmbeddedModelCompiles) {
  ASSERT_FALSE(EmbeddedModels().empty());
  for (const EmbeddedModel& m : EmbeddedModels()) {
    EXPECT_NO_THROW(LoadModelFromString(m.xml, std::string(m.name))) << m.name;
  }
}

}  // namespace
}  // namespace apprentice::envs
