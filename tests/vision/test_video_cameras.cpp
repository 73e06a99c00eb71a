// SPDX-License-Identifier: MIT
// Real cameras' input path on a video file: rendered pairs written as an MJPEG AVI (side
// by side, and as two files), read back through VideoCameras: every frame, in order, at
// its time in the file, the ball where it was drawn; the end of the file is the end of
// the stream, and a missing file an error naming it.
#include <gtest/gtest.h>

#include <unistd.h>
#include <cstdio>
#include <filesystem>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "headkit/device/errors.hpp"
#include "headkit/vision/blob_detector.hpp"
#include "headkit/vision/video_cameras.hpp"
#include "headkit/vision/view_renderer.hpp"
#include "vision_test_support.hpp"

namespace headkit::vision {
namespace {

namespace fs = std::filesystem;
using test_support::ManualClock;

constexpr int kFrames = 24;
constexpr double kFps = 30;

// The ball's image in frame k: across the left view, down the right one.
Eigen::Vector3d ball_in_camera(Eye eye, int k) {
  const double s = static_cast<double>(k) / kFrames;
  return eye == Eye::left ? Eigen::Vector3d(-250 + 500 * s, 40, 1500) : Eigen::Vector3d(-60, -250 + 500 * s, 1500);
}

cv::Mat render_eye(ViewRenderer& renderer, Eye eye, int k) {
  Scene scene;
  scene.planes.emplace_back(Point<Lab>(0, 0, 2500), Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), 5.0, 2);
  scene.balls.push_back({"ball", fixed_at(Point<Lab>(ball_in_camera(eye, k))), 25, 245});
  cv::RNG noise(k);
  cv::Mat image;
  renderer.render(scene, RigidTransform::identity(), 0, 1.0, noise, image);
  return image;
}

struct VideoFiles {
  fs::path dir = fs::temp_directory_path() / ("headkit_video_test_" + std::to_string(::getpid()));
  fs::path both = dir / "both.avi", left = dir / "left.avi", right = dir / "right.avi";
  VideoFiles() {
    fs::create_directories(dir);
    ViewRenderer renderer{Intrinsics{}};
    const int fourcc = cv::VideoWriter::fourcc('M', 'J', 'P', 'G');
    cv::VideoWriter sbs(both.string(), cv::CAP_OPENCV_MJPEG, fourcc, kFps, cv::Size(1024, 512));
    cv::VideoWriter l(left.string(), cv::CAP_OPENCV_MJPEG, fourcc, kFps, cv::Size(512, 512));
    cv::VideoWriter r(right.string(), cv::CAP_OPENCV_MJPEG, fourcc, kFps, cv::Size(512, 512));
    if (!sbs.isOpened() || !l.isOpened() || !r.isOpened())
      throw std::runtime_error("OpenCV's MJPEG writer did not open");
    for (int k = 0; k < kFrames; ++k) {
      const cv::Mat a = render_eye(renderer, Eye::left, k), b = render_eye(renderer, Eye::right, k);
      cv::Mat pair;
      cv::hconcat(a, b, pair);
      // In colour, as a camera records: grey MJPEG is not every decoder's.
      cv::Mat colour;
      cv::cvtColor(pair, colour, cv::COLOR_GRAY2BGR);
      sbs.write(colour);
      cv::cvtColor(a, colour, cv::COLOR_GRAY2BGR);
      l.write(colour);
      cv::cvtColor(b, colour, cv::COLOR_GRAY2BGR);
      r.write(colour);
    }
  }
  ~VideoFiles() {
    std::error_code ignored;
    fs::remove_all(dir, ignored);
  }
};

void expect_the_recording(VideoCameras& cameras, double opened_us, bool with_head) {
  const Intrinsics camera;
  double worst_px = 0;
  int k = 0;
  while (auto pair = cameras.next()) {
    ASSERT_LT(k, kFrames) << "more frames than were written";
    for (Eye eye : {Eye::left, Eye::right}) {
      const CameraFrame& f = pair->of(eye);
      EXPECT_EQ(f.sequence, static_cast<uint64_t>(k));
      EXPECT_NEAR(f.exposure_host_us, opened_us + 1e6 * k / kFps, 1.0);
      EXPECT_EQ(f.head.has_value(), with_head);
      ASSERT_EQ(f.image.type(), CV_8UC1);
      ASSERT_EQ(f.image.cols, 512);
      const auto found = detect_bright_blob(f.image);
      ASSERT_TRUE(found) << "frame " << k;
      worst_px = std::max(worst_px, (found->centre_px - camera.project(ball_in_camera(eye, k))).norm());
    }
    ++k;
  }
  EXPECT_EQ(k, kFrames);
  std::printf("through MJPEG: the ball within %.3f px\n", worst_px);
  EXPECT_LT(worst_px, 0.5);
}

TEST(VideoCameras, ASideBySideFileGivesEveryPairInOrderAtItsTimeWithTheBallWhereItWasDrawn) {
  const VideoFiles files;
  ManualClock manual;
  manual.now = 5e6;
  VideoCameras cameras(files.both.string(), Intrinsics{}, Intrinsics{}, {}, manual.clock());
  EXPECT_TRUE(cameras.is_file());
  EXPECT_NEAR(cameras.frame_hz(), kFps, 1e-6);
  expect_the_recording(cameras, 5e6, false);
}

TEST(VideoCameras, TwoFilesOneAnEyeGiveTheSamePairs) {
  const VideoFiles files;
  ManualClock manual;
  VideoCameraOptions options;
  options.head_at = [](double) { return std::optional<HeadAngles>(HeadAngles{0.1, 0.2, 0.3}); };
  VideoCameras cameras(files.left.string(), files.right.string(), Intrinsics{}, Intrinsics{}, options, manual.clock());
  expect_the_recording(cameras, 0, true);
}

TEST(VideoCameras, AFileThatIsNotThereIsAnErrorNamingIt) {
  ManualClock manual;
  try {
    VideoCameras cameras("/nonexistent/eyes.avi", Intrinsics{}, Intrinsics{}, {}, manual.clock());
    FAIL();
  } catch (const device::DeviceError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/eyes.avi"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace headkit::vision
