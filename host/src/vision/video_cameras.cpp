// SPDX-License-Identifier: MIT
#include "headkit/vision/video_cameras.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <opencv2/imgproc.hpp>

#include "headkit/device/errors.hpp"
#include "headkit/error.hpp"

namespace headkit::vision {
namespace {
bool is_device_number(const std::string& source) {
  return !source.empty() && source.size() < 4 &&
         std::all_of(source.begin(), source.end(), [](unsigned char c) { return std::isdigit(c) != 0; });
}
// 8-bit grey, whatever the camera gives: colour is converted, 16-bit depth scaled down.
cv::Mat grey_of(const cv::Mat& image) {
  cv::Mat grey = image;
  if (image.channels() != 1) {
    cv::cvtColor(image, grey, image.channels() == 4 ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGR2GRAY);
  }
  if (grey.depth() == CV_16U) grey.convertTo(grey, CV_8U, 1.0 / 256);
  else if (grey.depth() != CV_8U) grey.convertTo(grey, CV_8U);
  return grey;
}
}  // namespace

bool VideoCameras::open(cv::VideoCapture& capture, const std::string& source) {
  const bool device = is_device_number(source);
  // A path that is not there: say so, rather than let every backend of OpenCV try it.
  if (!device && source.find("://") == std::string::npos && !std::filesystem::exists(source)) {
    throw device::DeviceError("video cameras: no file '" + source + "'");
  }
  const bool opened = device ? capture.open(std::stoi(source)) : capture.open(source);
  if (!opened || !capture.isOpened()) throw device::DeviceError("video cameras: cannot open '" + source + "'");
  return !device && capture.get(cv::CAP_PROP_FRAME_COUNT) > 0;
}

VideoCameras::VideoCameras(Layout layout, const Intrinsics& left, const Intrinsics& right, VideoCameraOptions options,
                           HostClock clock)
    : side_by_side_(layout == Layout::side_by_side),
      left_model_(left),
      right_model_(right),
      options_(std::move(options)),
      clock_(std::move(clock)) {
  left_model_.validate();
  right_model_.validate();
}

VideoCameras::VideoCameras(const std::string& left_source, const std::string& right_source, const Intrinsics& left,
                           const Intrinsics& right, VideoCameraOptions options, HostClock clock)
    : VideoCameras(Layout::two_sources, left, right, std::move(options), std::move(clock)) {
  const bool left_file = open(left_, left_source);
  const bool right_file = open(right_, right_source);
  if (left_file != right_file) throw InvalidArgument("video cameras: one source is a file and the other live");
  opened(left_file);
}

VideoCameras::VideoCameras(const std::string& side_by_side_source, const Intrinsics& left, const Intrinsics& right,
                           VideoCameraOptions options, HostClock clock)
    : VideoCameras(Layout::side_by_side, left, right, std::move(options), std::move(clock)) {
  opened(open(left_, side_by_side_source));
}

void VideoCameras::opened(bool is_file) {
  is_file_ = is_file;
  const double fps = left_.get(cv::CAP_PROP_FPS);
  if (fps > 0) frame_hz_ = fps;
  opened_us_ = clock_.now_us();
}

CameraFrame VideoCameras::frame_of(Eye eye, cv::Mat image, double exposure_us, double delivered_us) const {
  CameraFrame frame;
  frame.eye = eye;
  frame.sequence = sequence_;
  frame.exposure_host_us = exposure_us;
  frame.delivered_host_us = delivered_us;
  if (options_.head_at) {
    frame.head = wait_for_head_state(options_.head_at, exposure_us, clock_, options_.head_state_wait_s);
  }
  if (options_.flange_at) frame.flange = options_.flange_at(exposure_us);
  frame.image = grey_of(image);
  return frame;
}

std::optional<StereoFrame> VideoCameras::next(double /*timeout_s: VideoCapture::read has its own*/) {
  cv::Mat left_image, right_image;
  const double file_frame = left_.get(cv::CAP_PROP_POS_FRAMES);  // the index of the frame about to be read
  // Both grabbed first, then decoded: two live cameras' frames as close in time as they
  // can be taken, under the one stamp.
  const bool left_grabbed = left_.grab();
  const bool right_grabbed = side_by_side_ || right_.grab();
  if (left_grabbed && right_grabbed) {
    left_.retrieve(left_image);
    if (!side_by_side_) right_.retrieve(right_image);
  }
  if (left_image.empty() || (!side_by_side_ && right_image.empty())) {
    if (is_file_) return std::nullopt;
    throw device::DeviceLost("video cameras: a live camera gave no frame (" +
                             std::string(left_image.empty() ? "left" : "right") + ")");
  }
  if (side_by_side_) {
    if (left_image.cols % 2 != 0) {
      throw device::DeviceError("video cameras: a side-by-side frame " + std::to_string(left_image.cols) +
                                " px wide does not split into two eyes");
    }
    const int half = left_image.cols / 2;
    right_image = left_image(cv::Rect(half, 0, half, left_image.rows)).clone();
    left_image = left_image(cv::Rect(0, 0, half, left_image.rows)).clone();
  }
  double exposure_us = 0;
  if (is_file_) {
    const double index = file_frame >= 0 ? file_frame : static_cast<double>(sequence_);
    exposure_us = opened_us_ + 1e6 * index / frame_hz_;
    if (options_.pace) clock_.sleep_until_us(exposure_us + 1e6 * options_.latency_s);
  } else {
    exposure_us = clock_.now_us() - 1e6 * options_.latency_s;
  }
  const double delivered = clock_.now_us();
  StereoFrame pair{frame_of(Eye::left, left_image, exposure_us, delivered),
                   frame_of(Eye::right, right_image, exposure_us, delivered)};
  ++sequence_;
  return pair;
}

}  // namespace headkit::vision
