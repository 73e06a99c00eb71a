// SPDX-License-Identifier: MIT
// The head as a vision program sees it: status in degrees, moves that are checked against
// the firmware's soft limits before anything is sent, waiting for a move to settle, smooth
// pursuit targets on the MCU's clock, and a telemetry recorder. Built on Session (one I/O
// thread); degrees at this interface, as everywhere users type or read angles.
#pragma once

#include <array>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "headkit/device/errors.hpp"
#include "headkit/device/geometry_check.hpp"
#include "headkit/device/head_track.hpp"
#include "headkit/device/late_target_watch.hpp"
#include "headkit/device/session.hpp"
#include "headkit/head_geometry.hpp"
#include "headkit/protocol/head_state.hpp"
#include "headkit/shared/drive_model.hpp"
#include "headkit/shared/eye.hpp"

namespace headkit::device {

inline constexpr int kHeadAxes = 3;
using AxisAngles_deg = std::array<double, kHeadAxes>;  // alt, az_left, az_right

struct AxisStatus {
  std::string name;
  double position_deg = 0, velocity_dps = 0, following_error_deg = 0;
  int effort_percent = 0;
  protocol::AxisState state = protocol::AxisState::disabled;
  bool homed = false;  // its position known (docs/servo.md, "Homing"); targets need it
};

struct HeadStatus {
  std::string firmware, board;
  int protocol_version = 0;
  uint32_t loop_rate_hz = 0;
  std::array<AxisStatus, kHeadAxes> axes;
  std::vector<std::string> faults;  // names of the fault flags set
  double host_time_us = 0;          // of the telemetry frame it came from
};

struct TelemetrySample {
  double host_time_us;      // its MCU stamp on the host clock (ClockSync): precise intervals
  double received_host_us;  // when the host got it: orders it against what the host sent
  protocol::Telemetry telemetry;
};

// One axis's drive as the head runs it (protocol AxisModelReport): SI units at the joint.
struct AxisDrive {
  drive::AxisModel model;
  drive::AxisGains gains;
  drive::MotionLimits board_saccade;  // the board's ceiling for saccades
  double soft_min_rad = 0, soft_max_rad = 0;
  // The wiring signs the loop runs on, and whether anyone confirmed them (bring_up.hpp).
  int motor_sign = 1, encoder_sign = 1;
  bool wiring_confirmed = false;
};

struct MoveResult {
  HeadStatus final;
  // From the firmware starting the move (the first frame showing it; MCU clock) to the
  // last frame outside the tolerance; 0 when the head was already there.
  double settle_ms;
};

// Joint angle <-> the wire's binary-angle steps.
int32_t steps_of_deg(double deg);
double deg_of_steps(int32_t steps);

// The library's head angles (radians) <-> the device's axes (degrees: alt, az_left, az_right).
AxisAngles_deg degrees_of(const HeadAngles& angles);
HeadAngles radians_of(const AxisAngles_deg& angles_deg);
// Where the axes are: a status's positions, or a telemetry frame's encoder angles.
AxisAngles_deg positions_of(const HeadStatus& status);
AxisAngles_deg positions_of(const protocol::Telemetry& telemetry);

class HeadClient {
 public:
  // Opens the port, handshakes and starts telemetry at `telemetry_hz`.
  static std::unique_ptr<HeadClient> open(const std::string& port, uint16_t telemetry_hz = 1000,
                                          const SessionOptions& options = {});
  HeadClient(std::unique_ptr<Session> session, uint16_t telemetry_hz);
  ~HeadClient() { session_.reset(); }  // stops the I/O thread before what its handler uses goes
  HeadClient(const HeadClient&) = delete;
  HeadClient& operator=(const HeadClient&) = delete;

  Session& session() { return *session_; }
  // The soft limits the firmware reported, in degrees.
  double min_deg(int axis) const;
  double max_deg(int axis) const;

  // The head now, from a telemetry frame received after this call (DeviceTimeout if none
  // arrives within a second; CommandRefused from a head of another schema, which sends
  // this host no telemetry).
  HeadStatus status();
  // Each of these returns once the head reports the state it asked for, and throws
  // DeviceFault (naming every axis's state and the faults) if that does not come within
  // its time: enable, the axes holding (0.5 s; an axis still braking from a stop is
  // waited for first, up to 1 s, before CommandRefused not_at_rest); disable, the axes
  // brought to rest and released (1 s); estop, every axis in its e-stop, decelerating to
  // rest and braked (1 s).
  HeadStatus enable(uint8_t axis_mask = protocol::kAllAxesMask);
  HeadStatus disable(uint8_t axis_mask = protocol::kAllAxesMask);
  HeadStatus estop();
  // Homes the axes in the mask (enabling any that are disabled first) and waits until each
  // has found its zero; the head then reports them homed. Throws DeviceFault naming each
  // axis that failed and its fault (home_switch_missing, unexpected_stop, index_missing,
  // homing_timeout) and the step it was in; CommandRefused if an axis could not start
  // (faulted or e-stopped: enable clears a fault). Blocks up to `timeout`.
  HeadStatus home(uint8_t axis_mask = protocol::kAllAxesMask,
                  std::chrono::milliseconds timeout = std::chrono::milliseconds(10000));
  // Each axis homed, from the latest telemetry.
  bool homed(uint8_t axis_mask = protocol::kAllAxesMask);
  // A saccade to these angles. InvalidArgument (naming the axis, the value and the limits)
  // if any is not finite or beyond a soft limit, DeviceFault if an axis is faulted or
  // e-stopped: nothing is sent then.
  void move_to(const AxisAngles_deg& target);
  // After move_to or look: a round trip to the firmware, then CommandRefused naming the
  // axis and angle if it refused a target since the call before (a limit narrowed by
  // set_limits, a plan that would pass a limit).
  void confirm_targets_taken();
  // Waits until every axis in the mask is in one of `states` and returns that status;
  // DeviceFault naming what it is instead after `timeout`.
  HeadStatus wait_for_state(uint8_t axis_mask, std::vector<protocol::AxisState> states,
                            std::chrono::milliseconds timeout, const std::string& what);
  // Waits until every axis holds within tolerance of the last move's target; throws
  // DeviceTimeout (naming the axes still off), or DeviceFault (each axis's state and fault
  // codes) when an axis faults, is e-stopped or is disabled.
  // A head found holding still away from the target with its reference where it stands
  // (the target never reached it: setpoints are not retransmitted) is sent the target
  // again, at most every 200 ms (targets_resent()).
  MoveResult wait_settled(double tolerance_deg = 0.05, std::chrono::milliseconds timeout = std::chrono::seconds(3));
  uint32_t targets_resent() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return targets_resent_;
  }
  // Centres (measured) pixel (x_hat, y_hat) in one eye: the host removes the lens
  // distortion of its camera for that eye (the head knows none) and sends the ideal pixel;
  // the firmware turns it into angles with the shared fixed-point code (fixation_target)
  // and its own camera constants. InvalidArgument if the pixel is beyond the lens model. wait_settled()
  // then waits for the angles the same code gives from the position this call saw;
  // returns those angles. GeometryMismatch (naming the keys) unless the head's geometry
  // and that eye's camera agree with the host's (check_geometry; the report's defaults
  // if it was never called); wait_settled() throws it when the head refused the target
  // for a geometry changed since the check.
  AxisAngles_deg look(Eye eye, double x_px, double y_px);

  // The head's geometry and camera (one for both eyes) against `host`'s: fetched, compared
  // key by key, and kept as what look() goes by. A mismatch is no error here: the result
  // names each key that differs (GeometryAgreement::describe), for the caller to warn.
  GeometryAgreement check_geometry(const HeadConfig& host = HeadConfig());
  // The last check's result (checked = false before one, or after this client set a
  // geometry or camera key).
  GeometryAgreement geometry_agreement() const;
  // Sets the head's geometry and camera keys to `host`'s (live: config_save keeps them),
  // then checks again and returns that check, which agrees unless the head refused a value
  // (CommandRefused naming it). InvalidArgument, nothing sent, if host's two cameras
  // differ (the head holds one camera for both eyes) or a value is beyond its key's range.
  GeometryAgreement push_geometry(const HeadConfig& host);
  // A pursuit target: where the axes are at host time `at_host_us` and how fast they move.
  void track(const AxisAngles_deg& position, const AxisAngles_deg& velocity_dps, double at_host_us);

  // The drive model, gains and limits an axis runs on, as the head reports them (not as
  // this host was built): what tune and bench servo compute their figures from.
  AxisDrive axis_drive(int axis);

  // The persistent configuration (docs/servo.md, "Persistent configuration"), by key name
  // and in the key's SI unit (radians: the CLI converts to degrees). config_set checks the
  // value against the key's type and range first (InvalidArgument naming the key, nothing
  // sent), then the head's checks (CommandRefused naming the key, the value and the
  // head's reason). A next-boot key (the loop rate) reads back as set, but runs only after
  // a save and a restart.
  double config_get(const std::string& key);
  void config_set(const std::string& key, double value);
  // Every key of the table, in its order, as the head holds them now.
  std::vector<std::pair<std::string, double>> config_all();
  // Writes them all to the head's flash (CommandRefused not_disabled unless every axis is
  // disabled, no_flash, flash_failed). An axis disabled but still coasting is waited for,
  // up to 1 s, so `disable()` then `config_save()` works straight after a move.
  protocol::ConfigSaved config_save();
  // Erases the flash: the next boot runs on the board's defaults; the values now stay.
  // Waits for coasting axes as config_save does.
  void config_erase();
  protocol::ConfigStatus config_status();

  // The worst lateness (ms) of the telemetry frames received since the last call: when
  // each reached the host after its MCU stamp (on the host clock). If none arrived, how
  // late the next one is already (now, less its stamp at the latest: a period after the
  // last one's), when it is; else NaN. For a streamer watching whether the link keeps up
  // (GovernedStream).
  double take_telemetry_lateness_ms();

  // The head's angles over the last ~2 s of telemetry, on the host clock: where the head
  // was at a camera frame's exposure (vision/camera_source.hpp). Fed by the I/O thread.
  const HeadTrack& head_track() const { return track_; }

  // Records every telemetry frame until stop_recording().
  void start_recording();
  std::vector<TelemetrySample> stop_recording();

 private:
  // Runs `request`, again while the head refuses it not_disabled with every axis disabled
  // (coasting to rest), for up to 1 s; blocks meanwhile.
  template <typename Request>
  auto once_every_axis_has_come_to_rest(Request&& request) -> decltype(request());
  void check_target(const AxisAngles_deg& target) const;
  // DeviceFault naming the first axis of the mask not homed in `st`.
  void require_homed(const HeadStatus& st, uint8_t axis_mask) const;
  void remember_target(const AxisAngles_deg& target);
  // GeometryMismatch if the head refused a pixel target for its geometry since look()
  // sent it (the check forgotten). Call with mutex_ held.
  void throw_if_geometry_refused();
  HeadStatus status_of(const TelemetrySample& s) const;
  // A DeviceFault for this status: `what`, each axis's state and the faults the firmware
  // reported for it, the head's fault flags.
  DeviceFault fault(const std::string& what, const HeadStatus& st) const;

  std::unique_ptr<Session> session_;
  mutable std::mutex mutex_;
  std::condition_variable fresh_;
  TelemetrySample latest_{};
  HeadTrack track_;
  uint64_t received_ = 0;
  double telemetry_period_us_ = 1000;
  bool recording_ = false;
  std::vector<TelemetrySample> recorded_;
  AxisAngles_deg target_deg_{};
  uint32_t rejected_seen_ = 0;          // target_rejected reports already accounted for
  GeometryAgreement geometry_;          // the head's geometry against host_geometry_
  HeadConfig host_geometry_;            // the host's, as last checked (the report's until then)
  uint32_t geometry_refused_seen_ = 0;  // geometry_mismatch reports already accounted for
  double target_sent_host_us_ = 0;
  uint32_t targets_resent_ = 0;                       // by wait_settled, to a head that never took its target
  static constexpr double kTargetResend_us = 200000;  // a head that has a target moves within a frame or two
  double worst_lateness_us_ = NAN;                    // since take_telemetry_lateness_ms()
};

}  // namespace headkit::device
