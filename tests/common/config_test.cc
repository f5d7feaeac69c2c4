#include "core/common/config.h"

#include <gtest/gtest.h>

#include "core/common/error.h"

namespace apprentice {
namespace {

Config Sample() {
  return Config::FromString("replay:\n  capacity: 1000\n  alpha: 0.6\nname: hopper\nsizes: [256, 256]\n",
                            "test.yaml");
}

TEST(ConfigTest, ReadsTypedFields) {
  Config c = Sample();
  EXPECT_EQ(c.Get<int>("replay.capacity"), 1000);
  EXPECT_DOUBLE_EQ(c.Get<double>("replay.alpha"), 0.6);
  EXPECT_EQ(c.Get<std::string>("name"), "hopper");
  EXPECT_EQ(c.Get<std::vector<int>>("sizes"), (std::vector<int>{256, 256}));
  EXPECT_EQ(c.Get<int>("replay.missing", 7), 7);
}

TEST(ConfigTest, WrongTypeNamesFileAndField) {
  Config c = Sample();
  try {
    c.Get<int>("name");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kConfig);
    EXPECT_NE(std::string(e.what()).find("test.yaml"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("'name'"), std::string::npos);
  }
  EXPECT_THROW(c.Get<int>("replay.alpha"), Error);   // 0.6 is not an integer
  EXPECT_THROW(c.Get<int>("replay.nothing"), Error);  // required and missing
}

TEST(ConfigTest, SectionKeepsPrefixInErrors) {
  Config s = Sample().Section("replay");
  EXPECT_EQ(s.Get<int>("capacity"), 1000);
  try {
    s.Get<std::string>("absent");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'replay.absent'"), std::string::npos) << e.what();
  }
}

TEST(ConfigTest, OverridesCreateAndReplaceFields) {
  Config c = Sample();
  c.ApplyOverride("replay.capacity=50");
  c.ApplyOverride("learner.lr=0.001");
  EXPECT_EQ(c.Get<int>("replay.capacity"), 50);
  EXPECT_DOUBLE_EQ(c.Get<double>("learner.lr"), 0.001);
  EXPECT_THROW(c.ApplyOverride("novalue"), Error);
  EXPECT_THROW(c.ApplyOverride("name.sub=1"), Error);  // 'name' is a scalar
}

TEST(ConfigTest, MalformedYamlAndMissingFileAreConfigErrors) {
  EXPECT_THROW(Config::FromString("a: [1, 2", "bad.yaml"), Error);
  EXPECT_THROW(Config::LoadFile("/nonexistent/apprentice.yaml"), Error);
}

TEST(ConfigTest, HashChangesWithContent) {
  Config a = Sample(), b = Sample();
  EXPECT_EQ(a.Hash(), b.Hash());
  b.ApplyOverride("replay.capacity=1");
  EXPECT_NE(a.Hash(), b.Hash());
}

}  // namespace
}  // namespace apprentice
