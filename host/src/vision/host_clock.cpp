// SPDX-License-Identifier: MIT
#include "headkit/vision/host_clock.hpp"

#include <chrono>
#include <thread>

#include "headkit/device/session.hpp"

namespace headkit::vision {
namespace {
template <class Now>
std::function<void(double)> sleeper(Now now) {
  return [now](double until_us) {
    const double wait_us = until_us - now();
    if (wait_us > 0) std::this_thread::sleep_for(std::chrono::microseconds(static_cast<int64_t>(wait_us)));
  };
}
}  // namespace

HostClock HostClock::of(const device::Session& session) {
  auto now = [&session] { return static_cast<double>(session.host_time_us()); };
  return {now, sleeper(now)};
}

HostClock HostClock::steady() {
  const auto epoch = std::chrono::steady_clock::now();
  auto now = [epoch] {
    return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - epoch).count();
  };
  return {now, sleeper(now)};
}

}  // namespace headkit::vision
