// SPDX-License-Identifier: MIT
// The head's recent angles on the host clock, from its telemetry: what the head was doing
// at a past instant (a camera frame's exposure), by linear interpolation between the two
// telemetry frames around it. A bounded ring (no growth while a program runs for hours):
// instants older than the ring holds, or inside a gap in the telemetry longer than
// max_gap_us, are unknown, not guessed.
//
// Thread-safe: the session's I/O thread adds while a camera thread reads.
#pragma once

#include <cstddef>
#include <mutex>
#include <optional>
#include <vector>

#include "headkit/head_geometry.hpp"

namespace headkit::device {

class HeadTrack {
 public:
  // capacity: telemetry frames kept (2048: the last ~2 s at the client's 1 kHz, longer at
  // a lower telemetry rate). max_gap_us: the longest gap between two frames interpolated
  // across (a link that stalled for longer says nothing of what the head did meanwhile).
  explicit HeadTrack(std::size_t capacity = 2048, double max_gap_us = 250000);

  // A telemetry frame's angles at its instant (MCU stamp on the host clock). A frame at
  // the newest's instant is a repeat and ignored. One before it (the clock sync's mapping
  // stepped back, or a restarted head) drops the frames at or after its instant and is
  // kept: the older frames still say where the head was then.
  void add(double host_time_us, const HeadAngles& angles);

  // The angles at host_us, interpolated between the frames either side of it; nullopt
  // when host_us is before the oldest frame kept, after the newest (not received yet:
  // wait for it), inside a gap over max_gap_us, not finite, or the track is empty.
  std::optional<HeadAngles> at(double host_us) const;
  // The oldest frame's instant; nullopt while empty. An instant before it will never be known.
  std::optional<double> oldest_us() const;

  // The newest frame's instant; nullopt while empty.
  std::optional<double> newest_us() const;
  void clear();

 private:
  struct Entry {
    double host_us;
    HeadAngles angles;
  };
  const Entry& nth_oldest(std::size_t i) const { return ring_[(head_ + i) % ring_.size()]; }

  mutable std::mutex mutex_;
  double max_gap_us_;
  std::vector<Entry> ring_;
  std::size_t head_ = 0;   // index of the oldest entry
  std::size_t count_ = 0;  // entries held
};

}  // namespace headkit::device
