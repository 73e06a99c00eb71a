// SPDX-License-Identifier: MIT
// FLANGE's poses from the arm, continuously: a thread that asks VAL WHERE back to back
// (ValArm::where_timed) and adds each pose, at the instant it was estimated to hold, to a
// FlangeTrack; and the functions a gaze hold takes from it (device/gaze_hold.hpp's
// hold_gaze_following and gaze_error_following), on the head session's clock.
// Threads: the feed's own polls from construction to stop() (or destruction); the track
// may be read from any thread meanwhile. Other commands to the same ValArm interleave
// with the polls whole (its mutex), each waiting at most one WHERE.
#pragma once

#include <atomic>
#include <exception>
#include <memory>
#include <thread>

#include "headkit/arm/flange_track.hpp"
#include "headkit/arm/val_arm.hpp"
#include "headkit/device/gaze_hold.hpp"
#include "headkit/device/head_client.hpp"

namespace headkit::arm {

class ValFlangeFeed {
 public:
  // FLANGE from WHERE's joint angles through `arm`'s forward kinematics (VAL's 0.001 deg
  // joints are finer than its 0.01 mm location).
  ValFlangeFeed(ValArm& val, const PumaParameters& arm, std::size_t fit_samples = 4);
  ~ValFlangeFeed();
  ValFlangeFeed(const ValFlangeFeed&) = delete;
  ValFlangeFeed& operator=(const ValFlangeFeed&) = delete;

  // Ends the polling; rethrows what stopped it early (DeviceLost, a reply that was not VAL's).
  void stop();

  const FlangeTrack& track() const { return *track_; }
  double polls_per_s() const;  // WHEREs kept a second so far
  // Blocks (polling every 5 ms) until the track holds `count` poses: DeviceTimeout naming
  // the port after timeout_s without them.
  void wait_for_poses(std::size_t count, double timeout_s = 5);
  // WHEREs left out of the track: their round trip was over 1.5 times the feed's quick one
  // (the lower quartile of its last 32) plus 0.5 ms, so their instant was too uncertain.
  std::size_t dropped() const { return dropped_; }

  // On `head`'s host_time_us clock (us): the pose extrapolated to that instant (for
  // hold_gaze_following) and, after the fact, interpolated (for gaze_error_following).
  // Each shares the track, so it stays valid after the feed is stopped and destroyed.
  device::FlangeAtHostTime extrapolated_on(device::HeadClient& head) const;
  device::FlangeAtHostTime interpolated_on(device::HeadClient& head) const;
  // The same on any clock, given in us: ValArm::now_s() = clock_us * 1e-6 + arm_minus_clock_s.
  device::FlangeAtHostTime extrapolated_on_clock(double arm_minus_clock_s) const;
  device::FlangeAtHostTime interpolated_on_clock(double arm_minus_clock_s) const;

 private:
  void poll();
  double head_clock_offset_s(device::HeadClient& head) const;

  ValArm& val_;
  PumaParameters arm_;
  std::shared_ptr<FlangeTrack> track_;
  std::atomic<bool> stopping_{false};
  std::atomic<std::size_t> dropped_{0};
  std::exception_ptr failure_;
  double started_s_ = 0;
  std::thread thread_;
};

}  // namespace headkit::arm
