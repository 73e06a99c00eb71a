// SPDX-License-Identifier: MIT
#include "headkit/arm/val_flange_feed.hpp"

#include <algorithm>
#include <chrono>
#include <deque>
#include <string>
#include <vector>

#include "headkit/device/errors.hpp"
#include "headkit/val_location.hpp"

namespace headkit::arm {
namespace {

// Between polls: room for another thread's command to take the line.
constexpr auto kBetweenPolls = std::chrono::microseconds(500);
// A WHERE is kept when its round trip is within this of the lower quartile of the feed's
// own last 32: not their best, nor the driver's (at 9600 baud a controller answers a WHERE
// after a pause in a burst, its transmitter idle, and back-to-back ones at the line's pace:
// against the quick ones of the moves before it, the feed once dropped every pose).
constexpr double kRoundTripKept = 1.5;
constexpr double kRoundTripSlack_s = 0.5e-3;
constexpr std::size_t kRoundTripsJudged = 32;

double lower_quartile(const std::deque<double>& values) {
  std::vector<double> sorted(values.begin(), values.end());
  const auto quartile = sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 4);
  std::nth_element(sorted.begin(), quartile, sorted.end());
  return *quartile;
}

}  // namespace

ValFlangeFeed::ValFlangeFeed(ValArm& val, const PumaParameters& arm, std::size_t fit_samples)
    : val_(val), arm_(arm), track_(std::make_shared<FlangeTrack>(fit_samples)), started_s_(ValArm::now_s()) {
  thread_ = std::thread([this] { poll(); });
}

ValFlangeFeed::~ValFlangeFeed() {
  stopping_ = true;
  if (thread_.joinable()) thread_.join();
}

void ValFlangeFeed::poll() {
  std::deque<double> own_round_trips_s;
  try {
    while (!stopping_) {
      const TimedWhere w = val_.where_timed();
      // A WHERE whose round trip was long (this host descheduled, the controller busy) has
      // a stamp as uncertain as half of it: ms of error, px of gaze at the arm's speed.
      // Only those near the feed's quick ones are kept, as the head's clock sync keeps only
      // its quickest exchanges.
      own_round_trips_s.push_back(w.round_trip_s);
      if (own_round_trips_s.size() > kRoundTripsJudged) own_round_trips_s.pop_front();
      if (w.round_trip_s <= kRoundTripKept * lower_quartile(own_round_trips_s) + kRoundTripSlack_s) {
        track_->add(w.host_s, t6_from_joints(arm_, w.where.joints) * flange_in_t6());
      } else {
        ++dropped_;
      }
      std::this_thread::sleep_for(kBetweenPolls);
    }
  } catch (...) {
    failure_ = std::current_exception();
  }
}

void ValFlangeFeed::stop() {
  stopping_ = true;
  if (thread_.joinable()) thread_.join();
  if (failure_) std::rethrow_exception(failure_);
}

void ValFlangeFeed::wait_for_poses(std::size_t count, double timeout_s) {
  const double deadline_s = ValArm::now_s() + timeout_s;
  while (track_->size() < count) {
    if (ValArm::now_s() > deadline_s) {
      throw device::DeviceTimeout("the arm on " + val_.port_name() + " gave no poses for " +
                                  std::to_string(static_cast<int>(timeout_s)) + " s");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

double ValFlangeFeed::polls_per_s() const {
  const double span_s = ValArm::now_s() - started_s_;
  return span_s > 0 ? static_cast<double>(track_->size()) / span_s : 0;
}

double ValFlangeFeed::head_clock_offset_s(device::HeadClient& head) const {
  // Both clocks are steady: the offset between them holds for the session.
  return ValArm::now_s() - static_cast<double>(head.session().host_time_us()) * 1e-6;
}

device::FlangeAtHostTime ValFlangeFeed::extrapolated_on_clock(double arm_minus_clock_s) const {
  return [track = track_, arm_minus_clock_s](double clock_us) {
    return track->extrapolated(clock_us * 1e-6 + arm_minus_clock_s);
  };
}

device::FlangeAtHostTime ValFlangeFeed::interpolated_on_clock(double arm_minus_clock_s) const {
  return [track = track_, arm_minus_clock_s](double clock_us) {
    return track->interpolated(clock_us * 1e-6 + arm_minus_clock_s);
  };
}

device::FlangeAtHostTime ValFlangeFeed::extrapolated_on(device::HeadClient& head) const {
  return extrapolated_on_clock(head_clock_offset_s(head));
}

device::FlangeAtHostTime ValFlangeFeed::interpolated_on(device::HeadClient& head) const {
  return interpolated_on_clock(head_clock_offset_s(head));
}

}  // namespace headkit::arm
