// SPDX-License-Identifier: MIT
#include "headkit/device/clock_sync.hpp"

#include <algorithm>
#include <cmath>

namespace headkit::device {
namespace {
constexpr int64_t kWrap = int64_t{1} << 24;
}

int64_t ClockSync::unwrap(uint32_t stamp_24) {
  const int64_t stamp = stamp_24 & (kWrap - 1);
  if (!has_last_) {
    has_last_ = true;
    last_mcu_us_ = stamp;
    return stamp;
  }
  // The step since the last stamp, taken the short way round the 24-bit circle.
  int64_t step = (stamp - last_mcu_us_) % kWrap;
  if (step < 0) step += kWrap;
  if (step >= kWrap / 2) step -= kWrap;
  last_mcu_us_ += step;
  return last_mcu_us_;
}

void ClockSync::add(int64_t host_sent_us, uint32_t mcu_stamp_24, int64_t host_received_us) {
  const int64_t mcu = unwrap(mcu_stamp_24);
  const double rtt = static_cast<double>(host_received_us - host_sent_us);
  if (rtt < 0) return;
  const double host_mid = 0.5 * static_cast<double>(host_sent_us + host_received_us);
  // An exchange further from the mapping than kNewEpochBeyond_us, beyond its own round
  // trip, is of another epoch of the MCU's clock (it restarted): nothing before it holds.
  if (fitted_ && std::abs(static_cast<double>(mcu) - mcu_at(host_mid)) > kNewEpochBeyond_us + rtt) {
    samples_.clear();
    arrivals_.clear();
  }
  samples_.push_back({host_mid, static_cast<double>(mcu), rtt});
  while (samples_.size() > window_) samples_.pop_front();
  const double now = static_cast<double>(host_received_us);
  const bool was_fitted = fitted_;
  const double mapped_before = was_fitted ? mcu_at(now) : 0.0;
  if (!was_fitted) first_received_us_ = now;
  fit();
  // Keep the mapping where it was at this instant and let it slew onto the new fit.
  const double jump = was_fitted ? mapped_before - fitted_mcu_at(now) : 0.0;
  const bool locked = now - first_received_us_ >= kLockAfter_us;
  correction_us_ = (locked && std::abs(jump) <= kStepBeyond_us) ? jump : 0.0;
  correction_from_us_ = now;
}

void ClockSync::arrived(uint32_t mcu_stamp_24, int64_t host_received_us) {
  const auto mcu = static_cast<double>(unwrap(mcu_stamp_24));
  const auto host = static_cast<double>(host_received_us);
  // Each bucket keeps its quickest arrival (the tightest bound); later fits stay above it.
  if (!arrivals_.empty() && host >= arrivals_.back().host_us && host - arrivals_.back().host_us < kArrivalBucket_us) {
    Arrival& bucket = arrivals_.back();
    if (mcu - host > bucket.mcu_us - bucket.host_us) bucket = {host, mcu};
  } else {
    arrivals_.push_back({host, mcu});
    while (arrivals_.size() > window_) arrivals_.pop_front();
  }
  if (!fitted_) return;
  const double behind_us = mcu - mcu_at(host);
  if (behind_us <= 0 || behind_us > kNewEpochBeyond_us) return;
  // The fit rises to pass through this arrival if it too is behind; the mapping passes
  // through it from now on, and slews onto the fit from there if that is still above.
  const double fit_behind_us = mcu - fitted_mcu_at(host);
  if (fit_behind_us > 0) offset_ += fit_behind_us;
  correction_us_ = mcu - fitted_mcu_at(host);
  correction_from_us_ = host;
  ++raises_;
  raised_us_ += behind_us;
}

void ClockSync::keep_above_arrivals() {
  // Buckets older than the window's exchanges say nothing about the current rate's line.
  const double oldest_us = samples_.front().host_mid_us - kArrivalBucket_us;
  while (!arrivals_.empty() && arrivals_.front().host_us < oldest_us) arrivals_.pop_front();
  double raise_us = 0;
  for (auto it = arrivals_.begin(); it != arrivals_.end();) {
    const double behind_us = it->mcu_us - fitted_mcu_at(it->host_us);
    if (behind_us > kNewEpochBeyond_us) {  // stamped in another epoch of the MCU's clock (a restart)
      it = arrivals_.erase(it);
      continue;
    }
    raise_us = std::max(raise_us, behind_us);
    ++it;
  }
  offset_ += raise_us;
}

double ClockSync::correction_at(double host_us) const {
  if (host_us <= correction_from_us_) return correction_us_;
  const double left = std::abs(correction_us_) - kSlewRate * (host_us - correction_from_us_);
  return left <= 0 ? 0.0 : std::copysign(left, correction_us_);
}

double ClockSync::mcu_at(double host_us) const { return fitted_mcu_at(host_us) + correction_at(host_us); }

double ClockSync::host_at(double mcu_us) const {
  // The mapping is three lines: the fit shifted by the whole correction (before the slew
  // began), the slew, the fit (after it ended); each increasing, so invert piecewise.
  const double slew_ends_us = correction_from_us_ + std::abs(correction_us_) / kSlewRate;
  if (mcu_us <= mcu_at(correction_from_us_)) return (mcu_us - offset_ - correction_us_) / rate_;
  if (mcu_us >= mcu_at(slew_ends_us)) return (mcu_us - offset_) / rate_;
  const double slope = rate_ - std::copysign(kSlewRate, correction_us_);
  return correction_from_us_ + (mcu_us - mcu_at(correction_from_us_)) / slope;
}

void ClockSync::fit() {
  min_rtt_us_ = samples_.front().rtt_us;
  for (const Sample& s : samples_) min_rtt_us_ = std::min(min_rtt_us_, s.rtt_us);
  // Least squares over the exchanges whose round trip was near the minimum, centred on
  // their means for conditioning.
  double n = 0, mh = 0, mm = 0;
  for (const Sample& s : samples_) {
    if (s.rtt_us > min_rtt_us_ + margin_us_) continue;
    n += 1;
    mh += s.host_mid_us;
    mm += s.mcu_us;
  }
  mh /= n;
  mm /= n;
  double shh = 0, shm = 0;
  for (const Sample& s : samples_) {
    if (s.rtt_us > min_rtt_us_ + margin_us_) continue;
    shh += (s.host_mid_us - mh) * (s.host_mid_us - mh);
    shm += (s.host_mid_us - mh) * (s.mcu_us - mm);
  }
  // The rate only from exchanges at least a second apart: over a few ms the MCU's stamps
  // (which may step once a millisecond, as the simulators' do) say nothing about drift,
  // and a wrong rate extrapolates into seconds of error. Until then, and never beyond
  // +-1 % (any crystal or RC oscillator), rate 1 with the offset from the mean.
  // The span of the exchanges fitted, not of all of them.
  double first = INFINITY, last = -INFINITY;
  for (const Sample& s : samples_) {
    if (s.rtt_us > min_rtt_us_ + margin_us_) continue;
    first = std::min(first, s.host_mid_us);
    last = std::max(last, s.host_mid_us);
  }
  rate_ = (n >= 2 && last - first >= 1e6 && shh > 0) ? std::clamp(shm / shh, 0.99, 1.01) : 1.0;
  offset_ = mm - rate_ * mh;
  keep_above_arrivals();
  fitted_ = true;
}

double ClockSync::host_time_of_stamp(uint32_t stamp_24, int64_t host_now_us) const {
  // The unwrapped MCU time nearest to what the MCU clock reads now.
  const double mcu_now = mcu_at(static_cast<double>(host_now_us));
  const double base = std::floor(mcu_now / static_cast<double>(kWrap)) * static_cast<double>(kWrap);
  double candidate = base + static_cast<double>(stamp_24 & (kWrap - 1));
  const double half_wrap = static_cast<double>(kWrap) / 2.0;  // 2^23, exact either way
  if (candidate - mcu_now > half_wrap) candidate -= kWrap;
  if (mcu_now - candidate > half_wrap) candidate += kWrap;
  return host_at(candidate);
}

}  // namespace headkit::device
