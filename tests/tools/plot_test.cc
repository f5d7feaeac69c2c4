#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <opencv2/imgcodecs.hpp>

#include "core/common/error.h"
#include "core/plot/line_plot.h"
#include "tests/common/subprocess.h"
#include "tools/curve_files.h"

namespace apprentice {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

fs::path TempDir() {
  fs::path dir = fs::temp_directory_path() / apprentice::testing::UniqueRunId("plot");
  fs::create_directories(dir);
  return dir;
}

TEST(PlotTest, NiceTicksCoverTheRange) {
  auto t = plot::NiceTicks(0, 1000, 5);
  ASSERT_FALSE(t.empty());
  EXPECT_DOUBLE_EQ(t.front(), 0);
  EXPECT_DOUBLE_EQ(t[1] - t[0], 200);
  EXPECT_LE(t.back(), 1000);
  EXPECT_TRUE(plot::NiceTicks(1, 1).empty());
}

TEST(PlotTest, WritesAValidPngOfTheExpectedSize) {
  const auto dir = TempDir();
  plot::Panel p{"t", "x", "y", {{"a", {0, 1, 2}, {0, 1, 4}}, {"b", {0, 2}, {3, 3}}}};
  const std::string path = (dir / "p.png").string();
  plot::WritePng(path, {p, p}, 320, 200);
  cv::Mat img = cv::imread(path);
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.cols, 640);
  EXPECT_EQ(img.rows, 200);
  // Something other than the white background was drawn.
  EXPECT_LT(cv::mean(img)[0], 254.0);
  EXPECT_THROW(plot::WritePng((dir / "none.png").string(), {}), Error);
}

TEST(PlotTest, CsvRoundTripAndErrorsNameFileAndLine) {
  const auto dir = TempDir();
  const std::string csv = (dir / "run.csv").string();
  {
    tools::RowLog log(csv, "");
    tools::MonitorRow r;
    for (int i = 0; i < 3; ++i) {
      r.wall_s = i;
      r.env_steps = 100 * i;
      r.eval_return = 10.0 * i;
      log.Append(r);
    }
  }
  auto cols = tools::ReadCsvColumns(csv);
  EXPECT_EQ(cols.at("env_steps"), (std::vector<double>{0, 100, 200}));
  EXPECT_EQ(cols.at("eval_return"), (std::vector<double>{0, 10, 20}));
  const std::string bad = (dir / "bad.csv").string();
  std::ofstream(bad) << "a,b\n1,2\n3,x\n";
  try {
    tools::ReadCsvColumns(bad);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.csv: line 3, column 'b'"), std::string::npos) << e.what();
  }
}

TEST(PlotTest, MonitorPlotCommandWritesPng) {
  const auto dir = TempDir();
  const std::string csv = (dir / "run.csv").string(), png = (dir / "curves.png").string();
  {
    tools::RowLog log(csv, "");
    tools::MonitorRow r;
    for (int i = 0; i < 5; ++i) {
      r.wall_s = i;
      r.env_steps = 1000 * i;
      r.eval_return = i * i;
      log.Append(r);
    }
  }
  apprentice::testing::ChildProcess plot(APPRENTICE_MONITOR, {"plot", "--csv", csv, "--out", png});
  EXPECT_EQ(plot.Wait(30s), 0);
  EXPECT_FALSE(cv::imread(png).empty());
  apprentice::testing::ChildProcess missing(APPRENTICE_MONITOR, {"plot", "--csv", (dir / "nope.csv").string(), "--out", png});
  EXPECT_EQ(missing.Wait(30s), 2);  // bad input file
}

}  // namespace
}  // namespace apprentice
