// SPDX-License-Identifier: MIT
#include "headkit/device/late_target_watch.hpp"

namespace headkit::device {

using protocol::FaultCode;

LateTargetWatch::LateTargetWatch(Session& session)
    : session_(session), late_before_(session.fault_tally(FaultCode::target_late).count) {}

uint32_t LateTargetWatch::refused_so_far() const {
  return session_.fault_tally(FaultCode::target_late).count - late_before_;
}

double LateTargetWatch::last_lateness_ms() const {
  const Session::FaultTally late = session_.fault_tally(FaultCode::target_late);
  return late.count == late_before_ ? 0.0 : late.last_detail / 1000.0;  // the detail is in us
}

void LateTargetWatch::check(const std::string& what) const {
  session_.command(protocol::Ping{});
  const uint32_t refused = refused_so_far();
  if (refused == 0) return;
  const double behind_ms = last_lateness_ms();
  throw LinkBehind(what + ": the link to the head ran " + std::to_string(static_cast<long>(behind_ms)) +
                       " ms behind: the firmware refused " + std::to_string(refused) +
                       " streamed targets as too late to follow, so nothing was measured (lower the stream "
                       "rate or the host's load)",
                   refused, behind_ms);
}

}  // namespace headkit::device
