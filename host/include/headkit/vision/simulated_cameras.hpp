// SPDX-License-Identifier: MIT
// The head's two cameras, simulated: each frame rendered (view_renderer.hpp) from where
// the head really was at the frame's exposure (its telemetry: device::HeadTrack, or any
// function of time), on the arm's FLANGE at that instant, and delivered after the
// camera's delays, as a real camera and frame grabber would.
//
// Timing, frame k: the exposure starts at start + k / frame_hz and lasts exposure_s; the
// frame is stamped at the middle of it and rendered as the scene and head were then (no
// motion blur); it is delivered transport_delay_s after the exposure ends (readout,
// transfer, the grabber). The visual delay, delivery less the stamp, is therefore
// exposure_s / 2 + transport_delay_s. Frames queue up to two deep while the program is
// busy; older ones are dropped and counted, as a grabber with two buffers would.
//
// next() renders on the calling thread (about 12 ms a pair) and sleeps on the clock.
#pragma once

#include <functional>
#include <memory>

#include "headkit/device/gaze_hold.hpp"  // SwayMotion
#include "headkit/gaze_jacobian.hpp"     // FlangeTwist
#include "headkit/head_geometry.hpp"
#include "headkit/vision/camera_source.hpp"
#include "headkit/vision/host_clock.hpp"
#include "headkit/vision/scene.hpp"
#include "headkit/vision/view_renderer.hpp"

namespace headkit::device {
class HeadTrack;
}

namespace headkit::vision {

struct SimulatedCameraOptions {
  int width_px = 512, height_px = 512;
  double frame_hz = 30;
  double exposure_s = 0.004;
  double transport_delay_s = 0.030;
  double noise_sigma = 2.0;  // grey levels
  uint32_t seed = 1;
  // How long a frame waits for the head's state at its exposure to arrive (telemetry
  // reaches the host a few ms after its instant) before next() gives up.
  double head_state_wait_s = 0.25;

  // InvalidArgument naming the first value out of range.
  void validate() const;
  double visual_delay_s() const { return exposure_s / 2 + transport_delay_s; }
};

// The head's angles at a host instant; nullopt while that instant's state is not known yet.
using HeadAnglesAt = std::function<std::optional<HeadAngles>(double host_us)>;
// Whether an instant's state can still arrive (false: it is older than anything the
// source keeps, and waiting for it is pointless). Optional beside a HeadAnglesAt.
using HeadStateCanArrive = std::function<bool(double host_us)>;
// FLANGE in LAB at a host instant (an arm's track, or a fixed pose).
using FlangeAt = std::function<Pose<Lab, Flange>(double host_us)>;

// The head's state at `exposure_us`, polled every millisecond on `clock` until it is known,
// for at most wait_s, or until `can_arrive` (when given) says it never will: nullopt then.
// Telemetry reaches the host a few ms after its instant; a camera source waits for it.
std::optional<HeadAngles> wait_for_head_state(const HeadAnglesAt& head_at, double exposure_us, const HostClock& clock,
                                              double wait_s, const HeadStateCanArrive& can_arrive = nullptr);

HeadAnglesAt head_angles_from(const device::HeadTrack& track);  // the track must outlive it
HeadStateCanArrive head_state_can_arrive(const device::HeadTrack& track);
FlangeAt fixed_flange(const Pose<Lab, Flange>& flange);
// FLANGE along a sway (gaze_hold.hpp) that starts at `start_host_us`, at its starting
// pose before then.
FlangeAt swaying_flange(const device::SwayMotion& sway, double start_host_us);
// FLANGE's twist at an instant (origin velocity and angular velocity, in LAB), by the
// difference over the `span_s` before it: any FlangeAt has one, an arm's track (which
// knows nothing of the future) as well as a motion known in closed form. A backward
// difference is the rate span_s / 2 ago: for a sway at f Hz the error is up to
// pi f span_s of its peak rate, 0.6 % at 1 Hz over the default 2 ms.
FlangeTwist flange_twist_of(const FlangeAt& flange, double host_us, double span_s = 0.002);

class SimulatedCameras : public CameraSource {
 public:
  // The scene's time 0 and frame 0's exposure start are the clock's instant at
  // construction. InvalidArgument from the options or a camera model.
  SimulatedCameras(Scene scene, const HeadGeometry& geometry, const Intrinsics& left, const Intrinsics& right,
                   HeadAnglesAt head_at, FlangeAt flange_at, const SimulatedCameraOptions& options, HostClock clock,
                   HeadStateCanArrive can_arrive = nullptr);

  // Blocks until the next frame's delivery (at most timeout_s away: DeviceTimeout at once
  // if it is further), then for the head's state at its exposure (at most
  // options.head_state_wait_s: DeviceTimeout; at once if `can_arrive` says it never
  // will), then renders the pair (about 12 ms at 512 x 512).
  std::optional<StereoFrame> next(double timeout_s = 1.0) override;
  const Intrinsics& intrinsics(Eye eye) const override;
  double frame_hz() const override { return options_.frame_hz; }
  uint64_t dropped() const override { return dropped_; }

  const SimulatedCameraOptions& options() const { return options_; }
  const Scene& scene() const { return scene_; }
  Scene& scene() { return scene_; }  // between frames: add or move balls
  double start_host_us() const { return start_us_; }
  // Where frame k's exposure is centred, on the host clock.
  double exposure_host_us(uint64_t k) const;
  // A ball's centre (LAB) at a host instant: the ground truth a test compares with.
  Point<Lab> ball_at(std::size_t ball, double host_us) const;

 private:
  CameraFrame render(Eye eye, uint64_t k, double exposure_us, const HeadAngles& head, const Pose<Lab, Flange>& flange,
                     double delivered_us);

  Scene scene_;
  HeadGeometry geometry_;
  ViewRenderer left_, right_;
  HeadAnglesAt head_at_;
  FlangeAt flange_at_;
  HeadStateCanArrive can_arrive_;
  SimulatedCameraOptions options_;
  HostClock clock_;
  double start_us_;
  uint64_t next_k_ = 0;
  uint64_t dropped_ = 0;
  cv::RNG rng_;
};

}  // namespace headkit::vision
