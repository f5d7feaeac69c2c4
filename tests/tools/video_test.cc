// apprentice-render writes a readable video with the expected frame count and real content.
#include <gtest/gtest.h>

#include <filesystem>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "tests/common/subprocess.h"

namespace apprentice {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

TEST(VideoTest, HopperVideoHasTheExpectedFramesAndContent) {
  const fs::path dir = fs::temp_directory_path() / apprentice::testing::UniqueRunId("video");
  fs::create_directories(dir);
  const std::string out = (dir / "hopper.avi").string();
  apprentice::testing::ChildProcess render(
      APPRENTICE_RENDER, {"--task", "hopper", "--out", out, "--max-frames", "40", "--width", "160", "--height", "120"});
  ASSERT_EQ(render.Wait(120s), 0);
  cv::VideoCapture video(out);
  ASSERT_TRUE(video.isOpened());
  int frames = 0;
  cv::Mat frame, first;
  while (video.read(frame)) {
    if (frames == 0) first = frame.clone();
    ++frames;
  }
  EXPECT_EQ(frames, 40);
  ASSERT_FALSE(first.empty());
  EXPECT_EQ(first.cols, 160);
  EXPECT_EQ(first.rows, 120);
  cv::Scalar mean, stddev;
  cv::meanStdDev(first, mean, stddev);
  EXPECT_GT(stddev[0] + stddev[1] + stddev[2], 10.0) << "the frame is flat: nothing was drawn";
  cv::imwrite((dir / "first_frame.png").string(), first);
}

TEST(VideoTest, NonMujocoTaskIsAClearError) {
  apprentice::testing::ChildProcess render(APPRENTICE_RENDER, {"--task", "cartpole", "--out", "/tmp/x.avi"});
  EXPECT_EQ(render.Wait(60s), 2);
}

}  // namespace
}  // namespace apprentice
