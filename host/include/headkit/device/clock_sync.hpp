// The MCU's clock seen from the host: each exchange gives (host send time, MCU time in the
// reply, host receive time). Exchanges with the smallest round trips bound the MCU time
// best, so only those near the minimum round trip of a recent window enter a least-squares
// line MCU = offset + rate * host, which then maps either way ("apply at MCU time T",
// telemetry timestamps). The MCU's 24-bit microsecond stamps are unwrapped first.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>

namespace headkit::device {

class ClockSync {
 public:
  explicit ClockSync(std::size_t window = 256, double rtt_margin_us = 50.0) : window_(window), margin_us_(rtt_margin_us) {}

  // One exchange: host clock (us) at send and at receive; the MCU's 24-bit stamp.
  void add(int64_t host_sent_us, uint32_t mcu_stamp_24, int64_t host_received_us);

  // MCU time (unwrapped us) at a host time, and back. Valid once ready().
  double mcu_at(int64_t host_us) const { return offset_ + rate_ * static_cast<double>(host_us); }
  double host_at(double mcu_us) const { return (mcu_us - offset_) / rate_; }
  // An MCU 24-bit stamp (e.g. on telemetry) as host time, taking the unwrap nearest now.
  double host_time_of_stamp(uint32_t mcu_stamp_24, int64_t host_now_us) const;

  bool ready() const { return fitted_; }
  double rate() const { return rate_; }
  double min_rtt_us() const { return min_rtt_us_; }
  std::size_t samples() const { return samples_.size(); }

 private:
  struct Sample {
    double host_mid_us, mcu_us, rtt_us;
  };
  int64_t unwrap(uint32_t stamp_24);
  void fit();

  std::size_t window_;
  double margin_us_;
  std::deque<Sample> samples_;
  bool has_last_ = false;
  int64_t last_mcu_us_ = 0;
  bool fitted_ = false;
  double offset_ = 0, rate_ = 1, min_rtt_us_ = 0;
};

}  // namespace headkit::device
