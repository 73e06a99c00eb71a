// SPDX-License-Identifier: MIT
// Real cameras (or recorded video) through OpenCV's VideoCapture: two sources, one per
// eye, or one side-by-side source whose left half is the left eye. A source is a device
// number ("0": /dev/video0) or anything VideoCapture opens (a file, a URL).
//
// Stamps: a live camera's frame is stamped latency_s before the host got it (the
// camera's exposure-to-delivery delay, which only a measurement of the real camera can
// give); a file's frames at their place in it (frame index / frame rate) from the
// source's opening, delivered as fast as they are read unless `pace` is set. The head's
// and the arm's state at the stamp come from the functions given, when given.
//
// next() blocks on VideoCapture's grab and retrieve, on the calling thread, for as long as
// the backend does (VideoCapture has no timeout of its own to give it), then up to
// head_state_wait_s for the head's state at the stamp.
#pragma once

#include <memory>
#include <opencv2/videoio.hpp>
#include <string>

#include "headkit/vision/camera_source.hpp"
#include "headkit/vision/host_clock.hpp"
#include "headkit/vision/simulated_cameras.hpp"  // HeadAnglesAt, FlangeAt

namespace headkit::vision {

struct VideoCameraOptions {
  double latency_s = 0.0;  // live: exposure to delivery
  bool pace = false;       // file: deliver each frame at its time, not at once
  HeadAnglesAt head_at;    // optional
  FlangeAt flange_at;      // optional
  // How long a frame waits for head_at to know its stamp (telemetry arrives a few ms after
  // its instant); then the frame goes without the head's state.
  double head_state_wait_s = 0.25;
};

class VideoCameras : public CameraSource {
 public:
  // Two sources. DeviceError naming the source when one cannot be opened,
  // InvalidArgument from a camera model.
  VideoCameras(const std::string& left_source, const std::string& right_source, const Intrinsics& left,
               const Intrinsics& right, VideoCameraOptions options, HostClock clock);
  // One side-by-side source.
  VideoCameras(const std::string& side_by_side_source, const Intrinsics& left, const Intrinsics& right,
               VideoCameraOptions options, HostClock clock);

  // nullopt when a file ends (or the two files' lengths differ and one has ended).
  // DeviceLost when a live camera gives no frame (unplugged, its stream ended);
  // DeviceError if a side-by-side frame has an odd width. timeout_s is not used: see above.
  std::optional<StereoFrame> next(double timeout_s = 1.0) override;
  const Intrinsics& intrinsics(Eye eye) const override { return eye == Eye::left ? left_model_ : right_model_; }
  double frame_hz() const override { return frame_hz_; }
  uint64_t dropped() const override { return 0; }  // VideoCapture does not say
  bool is_file() const { return is_file_; }

 private:
  // The camera models checked; the sources not yet open. (An enum, not a bool: a string
  // literal would convert to bool before it converted to std::string.)
  enum class Layout { two_sources, side_by_side };
  VideoCameras(Layout layout, const Intrinsics& left, const Intrinsics& right, VideoCameraOptions options,
               HostClock clock);
  // Opens one source; true if it is a file. DeviceError naming it if it cannot be opened.
  static bool open(cv::VideoCapture& capture, const std::string& source);
  // The rest of construction, once the sources are open: the frame rate, the epoch.
  void opened(bool is_file);
  CameraFrame frame_of(Eye eye, cv::Mat image, double exposure_us, double delivered_us) const;

  cv::VideoCapture left_, right_;
  bool side_by_side_;
  bool is_file_ = false;
  Intrinsics left_model_, right_model_;
  VideoCameraOptions options_;
  HostClock clock_;
  double opened_us_ = 0;
  double frame_hz_ = 30;
  uint64_t sequence_ = 0;
};

}  // namespace headkit::vision
