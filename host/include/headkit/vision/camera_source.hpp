// SPDX-License-Identifier: MIT
// Where a vision program's images come from: a pair of frames at a time (the head's two
// cameras, exposed together), each with the instant of its exposure on the host clock
// (the clock the head's telemetry is mapped onto: device/clock_sync.hpp), and the head's
// and the arm's state at that instant where the source knows them. A program written
// against this interface runs the same on the simulated cameras (simulated_cameras.hpp)
// and on real ones (video_cameras.hpp).
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <optional>

#include "headkit/camera.hpp"
#include "headkit/frames.hpp"
#include "headkit/head_geometry.hpp"
#include "headkit/pose.hpp"
#include "headkit/shared/eye.hpp"

namespace headkit::vision {

struct CameraFrame {
  Eye eye = Eye::left;
  uint64_t sequence = 0;                    // counts from 0; a gap is a frame dropped
  double exposure_host_us = 0;              // the middle of the exposure, host clock
  double delivered_host_us = 0;             // when the program got it: the visual delay is the difference
  std::optional<HeadAngles> head;           // the head's angles at the exposure
  std::optional<Pose<Lab, Flange>> flange;  // FLANGE in LAB at the exposure
  cv::Mat image;                            // 8-bit grey (CV_8UC1)
};

struct StereoFrame {
  CameraFrame left, right;
  const CameraFrame& of(Eye eye) const { return eye == Eye::left ? left : right; }
};

class CameraSource {
 public:
  virtual ~CameraSource() = default;
  // The next pair, blocking until it is delivered; nullopt at the end of a finite stream
  // (a video file). Throws DeviceTimeout if nothing comes within timeout_s. Call from one
  // thread at a time.
  virtual std::optional<StereoFrame> next(double timeout_s = 1.0) = 0;
  // The camera model of each eye's images.
  virtual const Intrinsics& intrinsics(Eye eye) const = 0;
  virtual double frame_hz() const = 0;
  // Frames the source had to drop because the program took them too slowly.
  virtual uint64_t dropped() const = 0;
};

}  // namespace headkit::vision
