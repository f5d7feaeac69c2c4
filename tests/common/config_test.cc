#include "core/common/config.h"

#include <gtest/gtest.h>

#include <functional>

#include "core/common/error.h"
#include "tests/common/config_error.h"

namespace apprentice {
namespace {

Config Sample() {
  return Config::FromString(
      "replay:\n  capacity: 1000\n  alpha: 0.6\nname: hopper\nsizes: [256, 256]\n", "test.yaml");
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
  EXPECT_THROW(c.Get<int>("replay.alpha"), Error);    // 0.6 is not an integer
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

// Found by tests/fuzz/fuzz_config.cc: a non-scalar mapping key made LeafKeys() throw a
// YAML::TypedBadConversion instead of an apprentice::Error. Such keys, too-deep nesting and alias
// expansions into huge trees are all config errors at load time.
TEST(ConfigTest, NonScalarKeysDeepNestingAndAliasBombsAreConfigErrors) {
  auto code = [](const std::string& yaml) {
    try {
      Config::FromString(yaml, "fuzz.yaml");
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("fuzz.yaml"), std::string::npos) << e.what();
      return e.code();
    }
    return ErrorCode::kInternal;  // loaded
  };
  EXPECT_EQ(code("a:\n  ? [x, y]\n  : 1\n"), ErrorCode::kConfig);
  EXPECT_EQ(code("{[k]: 1}\n"), ErrorCode::kConfig);
  EXPECT_EQ(code("a: " + std::string(100, '[') + std::string(100, ']') + "\n"), ErrorCode::kConfig);
  std::string bomb = "l0: &l0 [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]\n";
  for (int i = 1; i < 8; ++i) {
    bomb += "l" + std::to_string(i) + ": &l" + std::to_string(i) + " [";
    for (int j = 0; j < 10; ++j) bomb += (j ? ", *l" : "*l") + std::to_string(i - 1);
    bomb += "]\n";
  }
  EXPECT_EQ(code(bomb), ErrorCode::kConfig);
  Config c = Config::FromString("a: 1\n", "ok.yaml");
  EXPECT_THROW(c.ApplyOverride("b={[k]: 1}"), Error);
  EXPECT_EQ(code("base: &b {x: 1, y: [1, 2]}\nuse: *b\n"), ErrorCode::kInternal);
}

TEST(ConfigTest, HashChangesWithContent) {
  Config a = Sample(), b = Sample();
  EXPECT_EQ(a.Hash(), b.Hash());
  b.ApplyOverride("replay.capacity=1");
  EXPECT_NE(a.Hash(), b.Hash());
}

TEST(ConfigTest, DeclaredRangesAreCheckedWithAClearMessage) {
  Config c =
      Config::FromString("learner: {batch_size: -64, gamma: 1.5, lr: .nan, ok: 3}\n", "t.yaml");
  const Config l = c.Section("learner");
  // A negative count is named as such, not as "expected an integer".
  EXPECT_NE(apprentice::testing::ConfigErrorOf([&] {
              l.Get<uint32_t>("batch_size", 256u, {"batch", 1});
            }).find("must be >= 0, got -64"),
            std::string::npos);
  EXPECT_NE(apprentice::testing::ConfigErrorOf([&] {
              l.Get<int>("batch_size", 256, {"batch", 1});
            }).find("must be >= 1, got -64"),
            std::string::npos);
  EXPECT_NE(apprentice::testing::ConfigErrorOf([&] {
              l.Get<double>("gamma", 0.99, {"discount", 0, 1});
            }).find("'learner.gamma': must be <= 1"),
            std::string::npos);
  EXPECT_NE(apprentice::testing::ConfigErrorOf([&] { l.Get<double>("lr", 1e-3); }).find("finite"),
            std::string::npos);
  EXPECT_EQ(l.Get<int>("ok", 1, {"in range", 1, 3}), 3);
  EXPECT_EQ(l.Get<int>("absent", 2, {"the default is not range-checked against the file", 1, 3}),
            2);
}

TEST(ConfigTest, TheKeyLogRecordsWhatReadersAskedForAcrossSections) {
  Config c = Config::FromString("a: {b: 1, c: {d: 2}}\ne: x\n", "t.yaml");
  const Config a = c.Section("a");
  a.Get<int>("b", 0, {"the b", 0, 9});
  c.Has("e");
  EXPECT_TRUE(c.key_log().WasRead("a.b"));
  EXPECT_TRUE(c.key_log().WasRead("e"));
  EXPECT_FALSE(c.key_log().WasRead("a.c.d"));
  const std::vector<KeySpec> specs = c.key_log().Specs();
  ASSERT_EQ(specs.size(), 1u);
  EXPECT_EQ(specs[0].key, "a.b");
  EXPECT_EQ(specs[0].default_value, "0");
  EXPECT_EQ(specs[0].doc, "the b");
  EXPECT_EQ(c.LeafKeys({"a"}), (std::vector<std::string>{"a.b", "a.c.d"}));
  // A detached copy has a log of its own.
  const Config d = c.Detached();
  d.Get<int>("a.c.d");
  EXPECT_TRUE(d.key_log().WasRead("a.c.d"));
  EXPECT_FALSE(c.key_log().WasRead("a.c.d"));
}

TEST(ConfigTest, EditDistance) {
  EXPECT_EQ(EditDistance("batch_szie", "batch_size"), 2u);
  EXPECT_EQ(EditDistance("lamda1", "lambda1"), 1u);
  EXPECT_EQ(EditDistance("", "abc"), 3u);
  EXPECT_EQ(EditDistance("same", "same"), 0u);
}

}  // namespace
}  // namespace apprentice
