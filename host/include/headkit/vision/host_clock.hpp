// SPDX-License-Identifier: MIT
// The clock a camera source stamps its frames on: the head session's host clock (so a
// frame's exposure and the head's telemetry compare directly), or a test's own. Its
// sleep_until_us blocks the calling thread until that instant (at once if it is past).
#pragma once

#include <functional>

namespace headkit::device {
class Session;
}

namespace headkit::vision {

struct HostClock {
  std::function<double()> now_us;
  std::function<void(double until_us)> sleep_until_us;

  // The session's host clock (Session::host_time_us); the session must outlive the clock.
  static HostClock of(const device::Session& session);
  // A steady clock from the moment of this call.
  static HostClock steady();
};

}  // namespace headkit::vision
