// SPDX-License-Identifier: MIT
#include "headkit/vision/gaze_loop.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <mutex>
#include <thread>

#include "headkit/aiming.hpp"
#include "headkit/angles.hpp"
#include "headkit/device/head_client.hpp"
#include "headkit/error.hpp"
#include "headkit/stereo.hpp"

namespace headkit::vision {
namespace {

constexpr double kLostPenalty_px = 256;  // an eye that lost the target: off its retina

// Pursuit targets between frames: the firmware stops an axis that gets no pursuit target
// for 100 ms (kPursuitTimeout_ms), and a program at 30 Hz that is late by two frames, or
// drops one, would have it stop and start. So the last pursuit command is sent again every
// 20 ms, carried along its rates, from a thread of the commander's, for up to 0.3 s after
// it was given: a program that stalls longer than that lets the firmware's timeout stop
// the head, as it should. Every send holds mutex_, so the loop's and the thread's do not
// interleave.
class ClientCommander : public HeadCommander {
 public:
  static constexpr double kResendEvery_s = 0.020;
  static constexpr double kResendFor_s = 0.300;
  static constexpr double kLead_s = 0.010;

  ClientCommander(device::HeadClient& head, FlangeAt flange)
      : head_(head), flange_(std::move(flange)), resender_([this] { resend_until_stopped(); }) {}
  ~ClientCommander() override {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stopping_ = true;
    }
    wake_.notify_all();
    resender_.join();
  }
  ClientCommander(const ClientCommander&) = delete;
  ClientCommander& operator=(const ClientCommander&) = delete;

  double now_us() override { return static_cast<double>(head_.session().host_time_us()); }
  std::optional<HeadAngles> head_now() override {
    const auto newest = head_.head_track().newest_us();
    return newest ? head_.head_track().at(*newest) : std::nullopt;
  }
  Pose<Lab, Flange> flange_now() override { return flange_(now_us()); }
  FlangeTwist flange_twist_now() override { return flange_twist_of(flange_, now_us()); }
  void saccade(const HeadAngles& angles) override {
    std::lock_guard<std::mutex> lock(mutex_);
    pursuing_ = false;
    head_.move_to(clamped(device::degrees_of(angles)));
  }
  void stop_pursuit() override {
    std::lock_guard<std::mutex> lock(mutex_);
    pursuing_ = false;
  }
  void pursue(const HeadAngles& angles, const HeadRates& rates, double at_host_us) override {
    std::lock_guard<std::mutex> lock(mutex_);
    pursuing_ = true;
    angles_ = angles;
    rates_ = rates;
    at_us_ = at_host_us;
    given_us_ = now_us();
    send(angles, rates, at_host_us);
  }

 private:
  void resend_until_stopped() {
    std::unique_lock<std::mutex> lock(mutex_);
    while (!stopping_) {
      wake_.wait_for(lock, std::chrono::duration<double>(kResendEvery_s));
      if (stopping_ || !pursuing_) continue;
      const double now = now_us();
      if (now - given_us_ > 1e6 * kResendFor_s) continue;
      const double at = now + 1e6 * kLead_s;
      const double dt_s = (at - at_us_) / 1e6;
      const HeadAngles carried{angles_.alt_rad + rates_.alt_rad_s * dt_s,
                               angles_.az_left_rad + rates_.az_left_rad_s * dt_s,
                               angles_.az_right_rad + rates_.az_right_rad_s * dt_s};
      try {
        send(carried, rates_, at);
      } catch (...) {  // nothing may leave the thread: the loop's next call to the head says why
        pursuing_ = false;
      }
    }
  }
  // Call with mutex_ held.
  void send(const HeadAngles& angles, const HeadRates& rates, double at_host_us) {
    const device::AxisAngles_deg wanted = device::degrees_of(angles);
    const device::AxisAngles_deg position = clamped(wanted);
    device::AxisAngles_deg velocity{rad_to_deg(rates.alt_rad_s), rad_to_deg(rates.az_left_rad_s),
                                    rad_to_deg(rates.az_right_rad_s)};
    for (int a = 0; a < 3; ++a) {
      if (position[a] != wanted[a]) velocity[a] = 0;  // held at the clamp
    }
    head_.track(position, velocity, at_host_us);
  }
  device::AxisAngles_deg clamped(device::AxisAngles_deg deg) const {
    for (int a = 0; a < 3; ++a) deg[a] = std::clamp(deg[a], head_.min_deg(a) + 0.5, head_.max_deg(a) - 0.5);
    return deg;
  }

  device::HeadClient& head_;
  FlangeAt flange_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stopping_ = false, pursuing_ = false;
  HeadAngles angles_;
  HeadRates rates_;
  double at_us_ = 0, given_us_ = 0;
  std::thread resender_;  // last: starts once the rest is built
};

double median_of(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

double rms(const std::vector<double>& v) {
  if (v.empty()) return 0;
  double sum = 0;
  for (double x : v) sum += x * x;
  return std::sqrt(sum / static_cast<double>(v.size()));
}

}  // namespace

std::unique_ptr<HeadCommander> commander_for(device::HeadClient& head, FlangeAt flange) {
  return std::make_unique<ClientCommander>(head, std::move(flange));
}

GazeLoopRun run_gaze_loop(CameraSource& cameras, HeadCommander& head, GazeController& controller,
                          const GazeLoopOptions& options) {
  // However the loop ends, the pursuit ends with it.
  struct StopPursuitOnExit {
    HeadCommander& head;
    ~StopPursuitOnExit() { head.stop_pursuit(); }
  } stop_on_exit{head};
  GazeLoopRun run;
  const double start_us = head.now_us();
  run.start_host_us = start_us;
  std::optional<Pixel> last_left, last_right;
  while (head.now_us() - start_us < 1e6 * options.duration_s) {
    const auto pair = cameras.next(2.0);
    if (!pair) break;  // a file ended
    RetinalSample sample;
    sample.exposure_host_us = pair->left.exposure_host_us;
    const auto left = detect_bright_blob(pair->left.image, options.detector, last_left);
    const auto right = detect_bright_blob(pair->right.image, options.detector, last_right);
    if (left) sample.left_px = last_left = left->centre_px;
    if (right) sample.right_px = last_right = right->centre_px;
    const auto head_now = head.head_now();
    if (head_now && pair->left.head) {
      TargetSighting sighting;
      sighting.exposure_host_us = pair->left.exposure_host_us;
      sighting.head_at_exposure = *pair->left.head;
      sighting.flange_at_exposure = pair->left.flange.value_or(head.flange_now());
      sighting.left_px = sample.left_px;
      sighting.right_px = sample.right_px;
      const double now = head.now_us();
      if (const auto command = controller.on_sighting(sighting, now, *head_now, head.flange_now(),
                                                      head.flange_twist_now())) {
        sample.commanded = true;
        sample.handled_host_us = now;
        sample.kind = command->kind;
        sample.depth_mm = command->depth_mm;
        if (command->kind == GazeCommand::Kind::saccade) head.saccade(command->angles);
        else head.pursue(command->angles, command->rates, command->at_host_us);
      }
    }
    sample.head_at_exposure = pair->left.head;
    sample.flange_at_exposure = pair->left.flange.value_or(head.flange_now());
    if (options.on_frame) options.on_frame(*pair, sample);
    run.samples.push_back(sample);
  }
  // Stamps relative to the run's start, for figures_of's settle time.
  for (RetinalSample& s : run.samples) {
    s.exposure_host_us -= start_us;
    s.handled_host_us -= start_us;  // NaN stays NaN
  }
  run.figures = figures_of(run.samples, cameras.intrinsics(Eye::left), cameras.intrinsics(Eye::right),
                           options.settle_s);
  return run;
}

GazeLoopFigures figures_of(const std::vector<RetinalSample>& samples, const Intrinsics& left, const Intrinsics& right,
                           double settle_s) {
  GazeLoopFigures f;
  std::vector<double> errors, depths;
  for (const RetinalSample& s : samples) {
    if (s.commanded && s.kind == GazeCommand::Kind::saccade) ++f.saccades;
    if (s.exposure_host_us < 1e6 * settle_s) continue;
    ++f.frames;
    if (!s.left_px || !s.right_px) ++f.lost_frames;
    errors.push_back(s.left_px ? (*s.left_px - Pixel(left.centre_x_px, left.centre_y_px)).norm() : kLostPenalty_px);
    errors.push_back(s.right_px ? (*s.right_px - Pixel(right.centre_x_px, right.centre_y_px)).norm() : kLostPenalty_px);
    if (s.commanded) depths.push_back(s.depth_mm);
  }
  f.rms_px = rms(errors);
  f.worst_px = errors.empty() ? 0 : *std::max_element(errors.begin(), errors.end());
  const auto half = static_cast<std::ptrdiff_t>(errors.size() / 2);
  f.first_half_rms_px = rms(std::vector<double>(errors.begin(), errors.begin() + half));
  f.second_half_rms_px = rms(std::vector<double>(errors.begin() + half, errors.end()));
  if (!depths.empty()) f.median_depth_mm = median_of(depths);
  return f;
}

VergenceFigures vergence_of(const std::vector<RetinalSample>& samples, const HeadGeometry& geometry,
                            const Intrinsics& left, const Intrinsics& right,
                            const std::function<Point<Lab>(double sample_us)>& target_at, double settle_s) {
  VergenceFigures f;
  double sum2 = 0;
  std::vector<double> met_mm, target_mm;
  const Pixel left_centre(left.centre_x_px, left.centre_y_px), right_centre(right.centre_x_px, right.centre_y_px);
  for (const RetinalSample& s : samples) {
    if (s.exposure_host_us < 1e6 * settle_s || !s.head_at_exposure) continue;
    const HeadAngles& head = *s.head_at_exposure;
    const Point<Flange> target = s.flange_at_exposure.inverse() * target_at(s.exposure_host_us);
    const Eigen::Vector3d eyes_mid = (cam_pos<Eye::left>(geometry, head).origin().vector() +
                                      cam_pos<Eye::right>(geometry, head).origin().vector()) /
                                     2;
    try {
      const HeadAngles wanted = fixate(geometry, target);
      const double e = (head.az_left_rad - head.az_right_rad) - (wanted.az_left_rad - wanted.az_right_rad);
      sum2 += e * e;
      ++f.samples;
      target_mm.push_back((target.vector() - eyes_mid).norm());
      StereoOptions o;
      o.covariance = false;
      const StereoPoint met = StereoRig(geometry, head, left, right)
                                  .triangulate(StereoMethod::midpoint, left_centre, right_centre, o);
      if (met.ok()) met_mm.push_back((met.point.vector() - eyes_mid).norm());
    } catch (const Error&) {
      // A target the head cannot fixate (behind it): no vergence to compare.
    }
  }
  f.rms_deg = f.samples > 0 ? rad_to_deg(std::sqrt(sum2 / f.samples)) : std::nan("");
  f.axes_meet_at_mm = median_of(met_mm);
  f.target_at_mm = median_of(target_mm);
  return f;
}

SaccadeLatency saccade_latency_of(const std::vector<RetinalSample>& samples, double appeared_us, const Intrinsics& left,
                                  const Intrinsics& right, double on_px) {
  const double nan = std::nan("");
  SaccadeLatency latency{nan, nan};
  const Pixel left_centre(left.centre_x_px, left.centre_y_px), right_centre(right.centre_x_px, right.centre_y_px);
  const RetinalSample* shows = nullptr;
  for (const RetinalSample& s : samples) {
    if (shows == nullptr && s.exposure_host_us >= appeared_us) shows = &s;
    if (shows == nullptr) continue;
    if (std::isnan(latency.commanded_ms) && s.commanded && s.kind == GazeCommand::Kind::saccade) {
      latency.commanded_ms = (s.handled_host_us - shows->exposure_host_us) / 1e3;
    }
    const bool on = s.left_px && s.right_px && (*s.left_px - left_centre).norm() < on_px &&
                    (*s.right_px - right_centre).norm() < on_px;
    if (!std::isnan(latency.commanded_ms) && on) {
      latency.on_target_ms = (s.exposure_host_us - shows->exposure_host_us) / 1e3;
      break;
    }
  }
  return latency;
}

}  // namespace headkit::vision
