// With CYCLONEDDS_URI unset (ctest clears it for this test), the processes must use the
// compiled-in loopback profile, never Cyclone's multicast default.
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "core/dds/node.h"
#include "core/dds/participant.h"
#include "core/dds/reader.h"
#include "core/dds/writer.h"
#include "tests/common/subprocess.h"

namespace apprentice::dds {
namespace {

using namespace std::chrono_literals;

TEST(FallbackProfileTest, UnsetUriFallsBackToLoopback) {
  unsetenv("CYCLONEDDS_URI");
  const std::string& xml = LoopbackProfileXml();
  EXPECT_NE(xml.find("<AllowMulticast>false</AllowMulticast>"), std::string::npos);
  EXPECT_NE(xml.find("127.0.0.1"), std::string::npos);
  EXPECT_NE(xml.find("name=\"lo\""), std::string::npos);
  Node node({0, apprentice::testing::UniqueRunId("fallback"), "x"});  // creates the domain
  const char* uri = std::getenv("CYCLONEDDS_URI");
  ASSERT_NE(uri, nullptr);
  EXPECT_EQ(std::string(uri), xml);
  // And the domain it made works.
  Reader<Control> reader(node);
  Writer<Control> writer(node);
  ASSERT_TRUE(writer.WaitForReaders(1, 5s));
  Control c{};
  c.command = apprentice_msg_CONTROL_STOP;
  writer.Write(c);
  EXPECT_TRUE(reader.Wait(5s));
  // A URI that is already set is left alone.
  EXPECT_FALSE(EnsureDdsProfile());
}

}  // namespace
}  // namespace apprentice::dds
