// SPDX-License-Identifier: MIT
#include "headkit/vision/simulated_cameras.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "headkit/device/errors.hpp"
#include "headkit/device/head_track.hpp"
#include "headkit/error.hpp"

namespace headkit::vision {
namespace {
constexpr uint64_t kQueueDepth = 2;  // frames a grabber holds for a busy program
}

void SimulatedCameraOptions::validate() const {
  std::ostringstream why;
  if (!(frame_hz > 0 && frame_hz <= 1000)) why << "frame_hz " << frame_hz << " is not in (0, 1000]";
  else if (!(exposure_s >= 0 && exposure_s <= 1 / frame_hz))
    why << "exposure_s " << exposure_s << " is not within one frame";
  else if (!(transport_delay_s >= 0 && transport_delay_s <= 5))
    why << "transport_delay_s " << transport_delay_s << " is not in [0, 5]";
  else if (!(noise_sigma >= 0 && noise_sigma <= 100)) why << "noise_sigma " << noise_sigma << " is not in [0, 100]";
  else if (!(head_state_wait_s >= 0 && head_state_wait_s <= 10))
    why << "head_state_wait_s " << head_state_wait_s << " is not in [0, 10]";
  if (!why.str().empty()) throw InvalidArgument("simulated cameras: " + why.str());
}

std::optional<HeadAngles> wait_for_head_state(const HeadAnglesAt& head_at, double exposure_us, const HostClock& clock,
                                              double wait_s, const HeadStateCanArrive& can_arrive) {
  std::optional<HeadAngles> head = head_at(exposure_us);
  const double give_up_us = clock.now_us() + 1e6 * wait_s;
  while (!head && clock.now_us() < give_up_us && !(can_arrive && !can_arrive(exposure_us))) {
    clock.sleep_until_us(clock.now_us() + 1000);
    head = head_at(exposure_us);
  }
  return head;
}

HeadAnglesAt head_angles_from(const device::HeadTrack& track) {
  return [&track](double host_us) { return track.at(host_us); };
}

HeadStateCanArrive head_state_can_arrive(const device::HeadTrack& track) {
  return [&track](double host_us) {
    const auto oldest = track.oldest_us();
    return !oldest || host_us >= *oldest;
  };
}

FlangeAt fixed_flange(const Pose<Lab, Flange>& flange) {
  return [flange](double) { return flange; };
}

FlangeAt swaying_flange(const device::SwayMotion& sway, double start_host_us) {
  sway.at(0);  // InvalidArgument now, not on the first frame
  return [sway, start_host_us](double host_us) { return sway.at(std::max(host_us - start_host_us, 0.0) / 1e6).pose; };
}

FlangeTwist flange_twist_of(const FlangeAt& flange, double host_us, double span_s) {
  if (!(span_s > 0)) throw InvalidArgument("flange_twist_of: the span is not positive");
  const Pose<Lab, Flange> before = flange(host_us - 1e6 * span_s), now = flange(host_us);
  FlangeTwist twist;
  twist.linear_mm_s = (now.translation() - before.translation()) / span_s;
  const Eigen::AngleAxisd turn(now.rotation() * before.rotation().transpose());  // in LAB
  twist.angular_rad_s = turn.axis() * (turn.angle() / span_s);
  return twist;
}

SimulatedCameras::SimulatedCameras(Scene scene, const HeadGeometry& geometry, const Intrinsics& left,
                                   const Intrinsics& right, HeadAnglesAt head_at, FlangeAt flange_at,
                                   const SimulatedCameraOptions& options, HostClock clock,
                                   HeadStateCanArrive can_arrive)
    : scene_(std::move(scene)),
      geometry_(geometry),
      left_((options.validate(), left), options.width_px, options.height_px),
      right_(right, options.width_px, options.height_px),
      head_at_(std::move(head_at)),
      flange_at_(std::move(flange_at)),
      can_arrive_(std::move(can_arrive)),
      options_(options),
      clock_(std::move(clock)),
      start_us_(clock_.now_us()),
      rng_(options.seed) {
  if (!head_at_ || !flange_at_) throw InvalidArgument("simulated cameras: no head state or no FLANGE pose function");
}

const Intrinsics& SimulatedCameras::intrinsics(Eye eye) const {
  return eye == Eye::left ? left_.camera() : right_.camera();
}

double SimulatedCameras::exposure_host_us(uint64_t k) const {
  return start_us_ + 1e6 * (static_cast<double>(k) / options_.frame_hz + options_.exposure_s / 2);
}

Point<Lab> SimulatedCameras::ball_at(std::size_t ball, double host_us) const {
  return scene_.balls.at(ball).centre_at((host_us - start_us_) / 1e6);
}

std::optional<StereoFrame> SimulatedCameras::next(double timeout_s) {
  const double now = clock_.now_us();
  const double delay_us = 1e6 * (options_.exposure_s / 2 + options_.transport_delay_s);
  // Frames already delivered beyond the grabber's queue are gone.
  const double newest_delivered = std::floor(((now - delay_us - start_us_) / 1e6 - options_.exposure_s / 2) *
                                             options_.frame_hz);
  if (newest_delivered >= 0) {
    const auto newest = static_cast<uint64_t>(newest_delivered);
    if (newest + 1 > next_k_ + kQueueDepth) {
      const uint64_t keep_from = newest + 1 - kQueueDepth;
      dropped_ += keep_from - next_k_;
      next_k_ = keep_from;
    }
  }
  const uint64_t k = next_k_;
  const double exposure_us = exposure_host_us(k);
  const double delivery_us = exposure_us + delay_us;
  if (delivery_us - now > 1e6 * timeout_s) {
    throw device::DeviceTimeout("simulated cameras: the next frame is due in " +
                                std::to_string((delivery_us - now) / 1e3) + " ms, beyond the " +
                                std::to_string(timeout_s * 1e3) + " ms timeout");
  }
  clock_.sleep_until_us(delivery_us);
  // The head's state at the exposure: telemetry reaches the host a little after its
  // instant, so wait for it (a frame delivered with no delay asks at once).
  const std::optional<HeadAngles> head = wait_for_head_state(head_at_, exposure_us, clock_, options_.head_state_wait_s,
                                                             can_arrive_);
  if (!head) {
    const bool never = can_arrive_ && !can_arrive_(exposure_us);
    std::ostringstream why;
    why << "simulated cameras: no head state at frame " << k << "'s exposure (host " << exposure_us / 1e3 << " ms) ";
    if (never) why << "and none can come: it is older than the head's telemetry track holds";
    else why << "within " << options_.head_state_wait_s * 1e3 << " ms: is the head's telemetry running?";
    throw device::DeviceTimeout(why.str());
  }
  const Pose<Lab, Flange> flange = flange_at_(exposure_us);
  const double delivered = std::max(clock_.now_us(), delivery_us);
  StereoFrame pair{render(Eye::left, k, exposure_us, *head, flange, delivered),
                   render(Eye::right, k, exposure_us, *head, flange, delivered)};
  next_k_ = k + 1;
  return pair;
}

CameraFrame SimulatedCameras::render(Eye eye, uint64_t k, double exposure_us, const HeadAngles& head,
                                     const Pose<Lab, Flange>& flange, double delivered_us) {
  CameraFrame frame;
  frame.eye = eye;
  frame.sequence = k;
  frame.exposure_host_us = exposure_us;
  frame.delivered_host_us = delivered_us;
  frame.head = head;
  frame.flange = flange;
  const RigidTransform camera_in_lab = eye == Eye::left ? (flange * cam_pos<Eye::left>(geometry_, head)).transform()
                                                        : (flange * cam_pos<Eye::right>(geometry_, head)).transform();
  ViewRenderer& renderer = eye == Eye::left ? left_ : right_;
  renderer.render(scene_, camera_in_lab, (exposure_us - start_us_) / 1e6, options_.noise_sigma, rng_, frame.image);
  return frame;
}

}  // namespace headkit::vision
