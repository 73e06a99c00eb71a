// SPDX-License-Identifier: MIT
// A session with a head controller over any Transport: the handshake (identify, schema
// check, clock sync), commands that block until the firmware acknowledges them (window,
// retransmission, timeouts: headkit/protocol/reliability.hpp), fire-and-forget setpoints, a
// telemetry subscription, and a clear DeviceLost when the device goes away, after which
// reconnect() reopens the port and handshakes again. One I/O thread per session.
//
// Threads: every public member may be called from any thread. The I/O thread decodes
// what arrives and runs the telemetry handler, never with the session's lock held, so a
// handler may call what does not wait on the head: mcu_time_at(), host_time_us(),
// clock(), fault_tally(), telemetry_received()/lost(), send_setpoint(), connected(),
// last_error(), retransmissions(). What waits for the head's answer (command(), enable(),
// subscribe_telemetry(), request_stats(), reconnect()) needs the I/O thread free to read
// that answer: called from a handler it throws Error at once instead of deadlocking.
#pragma once

#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "headkit/device/clock_sync.hpp"
#include "headkit/device/errors.hpp"
#include "headkit/device/transport.hpp"
#include "headkit/protocol/frame.hpp"
#include "headkit/protocol/head_state.hpp"
#include "headkit/protocol/messages.hpp"
#include "headkit/protocol/reliability.hpp"

namespace headkit::device {

const char* nak_reason_name(protocol::NakReason reason);

struct SessionOptions {
  int baud = 921600;
  std::chrono::milliseconds command_timeout{2000};
  // What this host believes the schema is (tests set another to play a mismatched host).
  uint32_t host_schema_hash = protocol::kSchemaHash;
  // A ping this often when no command is in flight (0: never): keeps the clock sync
  // fitted over a long span and the firmware's watchdog fed.
  std::chrono::milliseconds keepalive{100};
};

class Session {
 public:
  using Clock = std::chrono::steady_clock;
  using TelemetryHandler = std::function<void(const protocol::Telemetry&, double host_time_us)>;

  // Opens the port (open_port) and handshakes. Throws PortUnavailable (the port cannot
  // be opened), DeviceTimeout, DeviceLost or ProtocolError.
  static std::unique_ptr<Session> open(const std::string& port, const SessionOptions& options = {});
  Session(std::unique_ptr<Transport> transport, const SessionOptions& options, std::string reopen_name = "");
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  const protocol::Identify& identity() const { return identity_; }
  bool schema_matches() const { return schema_differences_.empty(); }
  // Empty when the schemas agree; else which messages differ, by name.
  const std::string& schema_differences() const { return schema_differences_; }

  // Sends a command and waits for its ack. Throws CommandRefused (nak), DeviceTimeout,
  // DeviceLost. Enable is refused here, before anything is sent, when the schemas differ.
  template <class M>
  void command(const M& message) {
    static_assert(M::kTraffic == protocol::Traffic::command, "command() takes commands");
    uint8_t payload[protocol::kMaxPayloadSize] = {};  // zeroed: an empty message encodes nothing
    run_command(M::kId, M::kName, payload, protocol::encode_payload(message, payload));
  }
  void enable(uint8_t axis_mask);

  // Latest-wins setpoints: sent at once, never retransmitted.
  template <class M>
  void send_setpoint(const M& message) {
    static_assert(M::kTraffic == protocol::Traffic::setpoint, "send_setpoint() takes setpoints");
    uint8_t payload[protocol::kMaxPayloadSize];
    send_frame(M::kId, setpoint_sequence_++, 0, payload, protocol::encode_payload(message, payload));
  }

  // Starts (rate_hz > 0) or stops the telemetry stream. The handler runs on the I/O
  // thread, one frame at a time in arrival order, without the session's lock (see the
  // top of this file for what it may call); it should return quickly, as frames wait for
  // it. Once this returns, the handler it replaced is not running and is never called
  // again; stopping (rate 0) still hands it every frame sent before the firmware
  // stopped. A handler that throws ends the session: the next call throws DeviceLost
  // naming what it threw.
  void subscribe_telemetry(uint16_t rate_hz, TelemetryHandler handler);
  uint32_t telemetry_received() const;
  uint32_t telemetry_lost() const;
  // How much longer than the least round trip seen this session the slowest command
  // exchange since the last call took (ms; NaN if none completed and none is waiting),
  // an exchange still waiting counted by its age so far: the host-to-head direction
  // falling behind (a backlog in a pty or a USB bridge), which telemetry's lateness, the
  // other direction, does not show. For GovernedStream.
  double take_round_trip_excess_ms();

  // Asks the firmware for its stats (loop time, load, link counters) and returns them.
  protocol::Stats request_stats();
  // Asks the firmware for the drive model, gains and limits an axis (0..2) runs on.
  // InvalidArgument for another axis; ProtocolError if no valid report came before the ack.
  protocol::AxisModelReport request_axis_model(int axis);
  // The persistent configuration (protocol/config_keys.hpp): a key's value now, a save
  // (the record's sequence and size) and what the head booted from. Throw CommandRefused
  // (unknown_key, not_disabled, no_flash, ...), ProtocolError if no valid reply came
  // before the ack.
  protocol::ConfigValue request_config_value(uint16_t key);
  protocol::ConfigSaved save_config();
  protocol::ConfigStatus request_config_status();
  // The geometry and camera the head's pixel fixation runs on, and their hash.
  protocol::GeometryReport request_geometry();
  // Runs a bring-up pulse and waits (at most `timeout` after the ack) for the PulseReport
  // that ends it. Throws CommandRefused (the firmware's nak: not_disabled, out_of_range,
  // ...), DeviceTimeout if no report came, DeviceLost.
  protocol::PulseReport open_loop_pulse(const protocol::OpenLoopPulse& pulse, std::chrono::milliseconds timeout);
  // Homes the axes in the mask (Home; each must be enabled and holding) and waits, at most
  // `timeout` after the ack, for every one's HomeReport, which it returns in axis order
  // (a failed homing's report included: the caller names its fault). Throws
  // CommandRefused (not_holding, faulted), DeviceTimeout if a report did not come,
  // DeviceLost. The host must keep the link alive meanwhile (the keepalive does).
  std::vector<protocol::HomeReport> home(uint8_t axis_mask, std::chrono::milliseconds timeout);
  // The fault reports received since the last call (oldest first; at most 256 kept).
  std::vector<protocol::FaultReport> take_fault_reports();
  // How many reports of a code arrived since the session opened, and the last one's
  // detail (taken or not): for watching one kind across a stretch of work.
  struct FaultTally {
    uint32_t count = 0;
    int32_t last_detail = 0;
  };
  FaultTally fault_tally(protocol::FaultCode code) const;

  ClockSync clock() const;  // a copy, window and all: for inspection
  // The MCU time at a host time (clock().mcu_at() without copying the clock sync), as
  // every streamed setpoint needs it.
  double mcu_time_at(double host_us) const;
  // The session's own clock (us since it opened): the time base of telemetry handlers and
  // of mcu_time_at().
  int64_t host_time_us() const { return now_us(); }
  bool connected() const { return !lost_; }
  // Throws what ended the session (SessionTakenOver, DeviceLost), if it has ended.
  void throw_if_lost() const;
  std::string last_error() const;
  uint32_t retransmissions() const;

  // After DeviceLost: reopen the same port by name and handshake again.
  void reconnect();

  // The fault codes the firmware reported (FaultReport) naming `axis` since the last
  // enable, one bit per FaultCode (fault_bit); axis kAxes: those naming no axis.
  uint16_t reported_fault_bits(int axis) const;

 private:
  using Sender = protocol::CommandSender<8>;
  struct Pending {
    bool done = false;
    Sender::Outcome outcome = Sender::Outcome::pending;
    uint8_t reason = 0;
    uint8_t answered_as = 0;  // the message id the answer named, when it was not ours
  };

  void start(std::unique_ptr<Transport> transport);
  void stop();
  void handshake();
  void io_loop();
  // With mutex_ held: sends what is due; false (and the session lost) if the port failed.
  bool service_sender();
  void mark_lost(const DeviceLost& e);
  // With mutex_ held: an answer carried another session's nonce after ours had started
  // (nonce 0: the firmware restarted and has no session).
  void mark_taken_over(uint32_t other_nonce);
  [[noreturn]] void throw_lost() const;
  // With mutex_ held: whether an ack or nak is this session's, and names the command it
  // answers; records what is wrong if not.
  bool answer_is_ours(uint16_t sequence, uint8_t message_id, uint32_t nonce, uint64_t now);
  // With mutex_ held: a command was answered (or given up on).
  void finish(uint16_t sequence, Sender::Outcome outcome, uint8_t reason);
  void on_frame(const protocol::FrameHeader& header, const uint8_t* payload, std::size_t size);
  void run_command(uint8_t id, const char* name, const uint8_t* payload, std::size_t size, bool sync = false);
  void send_frame(uint8_t id, uint16_t sequence, uint8_t flags, const uint8_t* payload, std::size_t size);
  int64_t now_us() const;

  SessionOptions options_;
  std::string reopen_name_;
  std::unique_ptr<Transport> transport_;
  std::thread io_;
  std::atomic<bool> running_{false}, lost_{false};
  std::atomic<std::thread::id> io_id_{};  // the I/O thread's, while it runs

  mutable std::mutex error_mutex_;  // error_ alone, locked innermost (send_frame runs with or without mutex_)
  std::string error_;
  void set_error(const std::string& text);
  // Throws Error naming `what` when called on the I/O thread (a telemetry handler), which
  // alone reads the answer it would wait for.
  void refuse_on_io_thread(const char* what) const;
  // On the I/O thread, without mutex_: hands the frames decoded since the last call to
  // the telemetry handler.
  void deliver_telemetry();

  // Held by the I/O thread while it delivers telemetry and by subscribe_telemetry() while
  // it swaps the handler (taken before mutex_, never while holding it): a replaced
  // handler is never called after the swap.
  std::mutex delivery_mutex_;
  std::shared_ptr<const TelemetryHandler> delivering_;  // the handler of the frames below
  struct Delivery {
    protocol::Telemetry telemetry;
    double host_time_us;
  };
  std::vector<Delivery> deliveries_;  // I/O thread only: taken from to_deliver_ under mutex_

  mutable std::mutex mutex_;  // everything below
  std::condition_variable changed_;
  std::mutex write_mutex_;
  std::unique_ptr<Sender> sender_;
  std::map<uint16_t, Pending> pending_;
  protocol::FrameDecoder decoder_;
  protocol::Identify identity_;
  bool identified_ = false;
  protocol::SchemaReport firmware_schema_;
  bool schema_reported_ = false;
  std::string schema_differences_;

  ClockSync clock_;
  double least_round_trip_us_ = NAN, worst_round_trip_us_ = NAN;  // of first-try command exchanges
  protocol::LossCounter telemetry_loss_;
  protocol::Stats stats_;
  std::map<uint8_t, std::vector<uint8_t>> replies_;  // the last payload of each reply that precedes an ack
  // Sends `command` and returns the reply of type R that preceded its ack.
  template <class R, class C>
  R request_reply(const C& command);
  protocol::AxisModelReport axis_models_[protocol::kAxes];
  bool axis_model_reported_[protocol::kAxes] = {};
  protocol::PulseReport pulse_reports_[protocol::kAxes];
  uint32_t pulse_reports_seen_[protocol::kAxes] = {};  // counts, so a wait sees a new one
  protocol::HomeReport home_reports_[protocol::kAxes];
  uint32_t home_reports_seen_[protocol::kAxes] = {};
  std::vector<protocol::FaultReport> fault_reports_;
  FaultTally fault_tallies_[protocol::kFaultCodeCount];
  std::shared_ptr<const TelemetryHandler> telemetry_handler_;
  std::vector<Delivery> to_deliver_;  // decoded, not yet handed to telemetry_handler_
  uint16_t reported_fault_bits_[protocol::kAxes + 1] = {};
  std::atomic<uint16_t> setpoint_sequence_{0};
  uint32_t session_nonce_ = 0;
  bool seen_own_session_ = false;  // an answer with this session's nonce arrived
  std::atomic<bool> taken_over_{false};
  int foreign_version_ = -1;         // the protocol version of frames of another version seen
  int32_t keepalive_sequence_ = -1;  // the ping in flight, if any
  int64_t last_queued_us_ = 0;
  Clock::time_point epoch_ = Clock::now();
};

}  // namespace headkit::device
