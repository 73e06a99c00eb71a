// SPDX-License-Identifier: MIT
// Watches a stretch of streaming for pursuit targets the firmware refused as too late to
// follow (FaultCode::target_late: the link ran behind). Made before the stream;
// refused_so_far() is a cheap look during it (what has arrived: refusals still on the
// way are not counted yet); check() after it waits a round trip (a ping: refusals still
// on the way arrive before its ack) and throws LinkBehind, naming `what`, how many were
// refused and how far behind the link ran, if any were refused since.
#pragma once

#include <cstdint>
#include <string>

#include "headkit/device/session.hpp"

namespace headkit::device {

class LateTargetWatch {
 public:
  explicit LateTargetWatch(Session& session);
  // Targets refused as late since construction, as far as the session has heard.
  uint32_t refused_so_far() const;
  // How late (ms) the last refused target was, as the firmware reported it; 0 if none.
  double last_lateness_ms() const;
  void check(const std::string& what) const;

 private:
  Session& session_;
  uint32_t late_before_;
};

}  // namespace headkit::device
