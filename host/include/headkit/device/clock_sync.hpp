// SPDX-License-Identifier: MIT
// The MCU's clock seen from the host: each exchange gives (host send time, MCU time in the
// reply, host receive time). Exchanges with the smallest round trips bound the MCU time
// best, so only those near the minimum round trip of a recent window enter a least-squares
// line MCU = offset + rate * host, which then maps either way ("apply at MCU time T",
// telemetry timestamps). The MCU's 24-bit microsecond stamps are unwrapped first.
//
// The mapping is never stepped once the clock is locked (the first half second of
// exchanges): when a quicker exchange moves the fit, the mapping slews onto it at 0.5 %
// (5 us per ms), as NTP slews a system clock. Everything stamped through it (streamed
// targets, telemetry times) then stays continuous: a millisecond step would be a step
// of the eyes' reference mid-pursuit, 1.7 px at 100 deg/s. Jumps beyond 20 ms (a restarted
// MCU) are stepped.
//
// One exception, bounded by causality: every frame the MCU sends carries the MCU time it
// was built at, so it cannot reach the host before that time. arrived() takes each one;
// a frame that the mapping says arrived before it was stamped proves the mapping behind
// the MCU's clock, and the mapping is raised at once to pass through it (and the fit with
// it, and every later fit stays above the quickest arrival of each 100 ms). The midpoint
// of a round trip is only a guess at the stamp's instant: a reply held up on its way back
// (a busy host, or an emulated MCU whose clock fell behind and caught up) puts it late.
// Such a raise is the size of that hold-up, never more. The QEMU head's clock, starved of
// host CPU, lags real time by up to its 80 ms catch-up and then jumps back onto it; a fit
// made while it lagged keeps its quick exchanges for the whole window, so only the frames
// show the jump. A stamp more than a second off is of another epoch of the MCU's clock: a
// raise is not taken, and an exchange that far off starts the window afresh (a restarted
// MCU also ends the session, and a new session starts a new ClockSync).
//
// Not thread-safe: the session calls it under its lock, from its reader thread.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>

namespace headkit::device {

class ClockSync {
 public:
  explicit ClockSync(std::size_t window = 256, double rtt_margin_us = 50.0)
      : window_(window), margin_us_(rtt_margin_us) {}

  // One exchange: host clock (us) at send and at receive; the MCU's 24-bit stamp.
  void add(int64_t host_sent_us, uint32_t mcu_stamp_24, int64_t host_received_us);
  // Any frame from the MCU: its header's 24-bit stamp and the host clock (us) when it had
  // been received (an upper bound on its arrival is what is needed: read after the fact).
  void arrived(uint32_t mcu_stamp_24, int64_t host_received_us);

  // MCU time (unwrapped us) at a host time, and back: continuous and increasing in
  // host time. Valid once ready().
  double mcu_at(double host_us) const;
  double host_at(double mcu_us) const;
  // An MCU 24-bit stamp (e.g. on telemetry) as host time, taking the unwrap nearest now.
  double host_time_of_stamp(uint32_t mcu_stamp_24, int64_t host_now_us) const;

  bool ready() const { return fitted_; }
  double rate() const { return rate_; }
  // How far the mapping still is from the fit at a host time (us; 0 once slewed onto it).
  double slew_remaining_us(double host_us) const { return correction_at(host_us); }

  static constexpr double kSlewRate = 0.005;
  static constexpr double kStepBeyond_us = 20000;
  static constexpr double kLockAfter_us = 500000;
  static constexpr double kArrivalBucket_us = 100000;
  // Beyond this (and a frame's or exchange's own round trip) a stamp is of another epoch
  // of the MCU's clock: a raise is not taken, and an exchange starts the window afresh.
  static constexpr double kNewEpochBeyond_us = 1e6;
  double min_rtt_us() const { return min_rtt_us_; }
  std::size_t samples() const { return samples_.size(); }
  // How many times an arrival raised the mapping, and by how much in all (us).
  std::size_t causality_raises() const { return raises_; }
  double causality_raised_us() const { return raised_us_; }

 private:
  struct Sample {
    double host_mid_us, mcu_us, rtt_us;
  };
  struct Arrival {
    double host_us, mcu_us;  // the quickest of a bucket: the largest mcu - host
  };
  int64_t unwrap(uint32_t stamp_24);
  void fit();
  void keep_above_arrivals();
  double fitted_mcu_at(double host_us) const { return offset_ + rate_ * host_us; }
  double correction_at(double host_us) const;

  std::size_t window_;
  double margin_us_;
  std::deque<Sample> samples_;
  bool has_last_ = false;
  int64_t last_mcu_us_ = 0;
  bool fitted_ = false;
  double offset_ = 0, rate_ = 1, min_rtt_us_ = 0;  // the fit
  // mapping = fit + correction; the correction is correction_us_ up to host time
  // correction_from_us_, then shrinks to 0 at kSlewRate.
  double correction_us_ = 0, correction_from_us_ = 0;
  double first_received_us_ = 0;
  std::deque<Arrival> arrivals_;  // one per kArrivalBucket_us, as many buckets as window_
  std::size_t raises_ = 0;
  double raised_us_ = 0;
};

}  // namespace headkit::device
