// SPDX-License-Identifier: MIT
#include "headkit/device/head_track.hpp"

#include <algorithm>
#include <cmath>

namespace headkit::device {

HeadTrack::HeadTrack(std::size_t capacity, double max_gap_us)
    : max_gap_us_(max_gap_us), ring_(std::max<std::size_t>(capacity, 2)) {}

void HeadTrack::add(double host_time_us, const HeadAngles& angles) {
  if (!std::isfinite(host_time_us)) return;
  std::lock_guard<std::mutex> lock(mutex_);
  if (count_ > 0 && host_time_us == nth_oldest(count_ - 1).host_us) return;       // a repeat
  while (count_ > 0 && host_time_us <= nth_oldest(count_ - 1).host_us) --count_;  // a step back
  if (count_ < ring_.size()) {
    ring_[(head_ + count_) % ring_.size()] = {host_time_us, angles};
    ++count_;
  } else {
    ring_[head_] = {host_time_us, angles};  // over the oldest
    head_ = (head_ + 1) % ring_.size();
  }
}

std::optional<HeadAngles> HeadTrack::at(double host_us) const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (count_ == 0 || !std::isfinite(host_us)) return std::nullopt;
  if (host_us < nth_oldest(0).host_us || host_us > nth_oldest(count_ - 1).host_us) return std::nullopt;
  // Binary search for the first entry at or after host_us.
  std::size_t lo = 0, hi = count_ - 1;
  while (lo < hi) {
    const std::size_t mid = (lo + hi) / 2;
    if (nth_oldest(mid).host_us < host_us) lo = mid + 1;
    else hi = mid;
  }
  const Entry& after = nth_oldest(lo);
  if (lo == 0 || after.host_us == host_us) return after.angles;
  const Entry& before = nth_oldest(lo - 1);
  if (after.host_us - before.host_us > max_gap_us_) return std::nullopt;
  const double w = (host_us - before.host_us) / (after.host_us - before.host_us);
  const auto mix = [w](double a, double b) { return a + w * (b - a); };
  return HeadAngles{mix(before.angles.alt_rad, after.angles.alt_rad),
                    mix(before.angles.az_left_rad, after.angles.az_left_rad),
                    mix(before.angles.az_right_rad, after.angles.az_right_rad)};
}

std::optional<double> HeadTrack::newest_us() const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (count_ == 0) return std::nullopt;
  return nth_oldest(count_ - 1).host_us;
}

std::optional<double> HeadTrack::oldest_us() const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (count_ == 0) return std::nullopt;
  return nth_oldest(0).host_us;
}

void HeadTrack::clear() {
  std::lock_guard<std::mutex> lock(mutex_);
  count_ = 0;
  head_ = 0;
}

}  // namespace headkit::device
