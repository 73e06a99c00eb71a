// SPDX-License-Identifier: MIT
// A head in a test's own time, for the visual loop's tests: each axis follows its
// reference (a saccade's target, or a pursuit target's position plus its rate times the
// time since) at up to 300 deg/s and 5000 deg/s^2, braking time-optimally onto it, stepped
// every millisecond; its angles go into a HeadTrack as the firmware's telemetry would. Its
// clock moves only when slept on, and sleeping steps the head, so a loop of a few seconds
// runs in the time its rendering takes. FLANGE is where `flange` puts it (still, unless
// told), on the same clock.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

#include "headkit/device/head_track.hpp"
#include "headkit/vision/gaze_loop.hpp"
#include "headkit/vision/host_clock.hpp"

namespace headkit::vision::test_support {

class VirtualHead : public HeadCommander {
 public:
  static constexpr double kMaxRate_rad_s = 300 * 3.141592653589793 / 180;
  static constexpr double kMaxAccel_rad_s2 = 5000 * 3.141592653589793 / 180;
  static constexpr double kStep_us = 1000;

  explicit VirtualHead(const HeadAngles& start, FlangeAt flange = fixed_flange(Pose<Lab, Flange>::identity()))
      : angle_{start.alt_rad, start.az_left_rad, start.az_right_rad}, flange_(std::move(flange)) {
    reference_ = angle_;
    track_.add(now_, angles());
  }

  HostClock clock() {
    return {[this] { return now_; }, [this](double until_us) { advance_to(until_us); }};
  }
  double now_us() override { return now_; }
  std::optional<HeadAngles> head_now() override { return angles(); }
  Pose<Lab, Flange> flange_now() override { return flange_(now_); }
  FlangeTwist flange_twist_now() override { return flange_twist_of(flange_, now_); }
  const FlangeAt& flange() const { return flange_; }
  void saccade(const HeadAngles& a) override {
    reference_ = {a.alt_rad, a.az_left_rad, a.az_right_rad};
    rate_ = {0, 0, 0};
    reference_at_us_ = now_;
    ++saccades_;
  }
  void pursue(const HeadAngles& a, const HeadRates& r, double at_host_us) override {
    reference_ = {a.alt_rad, a.az_left_rad, a.az_right_rad};
    rate_ = {r.alt_rad_s, r.az_left_rad_s, r.az_right_rad_s};
    reference_at_us_ = at_host_us;
  }

  void stop_pursuit() override {
    reference_ = angle_;  // hold where it is
    rate_ = {0, 0, 0};
    reference_at_us_ = now_;
    ++stops_;
  }
  int stops() const { return stops_; }

  void advance_to(double until_us) {
    while (now_ + kStep_us <= until_us) step();
    now_ = std::max(now_, until_us);
  }
  HeadAngles angles() const { return {angle_[0], angle_[1], angle_[2]}; }
  const device::HeadTrack& track() const { return track_; }
  int saccades() const { return saccades_; }

 private:
  void step() {
    const double dt = kStep_us / 1e6;
    now_ += kStep_us;
    for (int a = 0; a < 3; ++a) {
      const double ref = reference_[a] + rate_[a] * (now_ - reference_at_us_) / 1e6;
      const double error = ref - angle_[a];
      // Time-optimal braking onto the moving reference, within the rate limit.
      const double closing = std::copysign(
          std::min(std::sqrt(2 * kMaxAccel_rad_s2 * std::abs(error)), 200.0 * std::abs(error)), error);
      const double wanted = std::clamp(rate_[a] + closing, -kMaxRate_rad_s, kMaxRate_rad_s);
      velocity_[a] += std::clamp(wanted - velocity_[a], -kMaxAccel_rad_s2 * dt, kMaxAccel_rad_s2 * dt);
      angle_[a] += velocity_[a] * dt;
    }
    track_.add(now_, angles());
  }

  double now_ = 0;
  std::array<double, 3> angle_{}, velocity_{}, reference_{}, rate_{};
  FlangeAt flange_;
  double reference_at_us_ = 0;
  int saccades_ = 0, stops_ = 0;
  device::HeadTrack track_{4096};
};

}  // namespace headkit::vision::test_support
