// SPDX-License-Identifier: MIT
// The host's end of the head's serial link, on the emulated wire: frames commands and
// setpoints with protocol/'s codec exactly as the host's session does (a sync'ed identify
// request first, then numbered commands and setpoints), queues their bytes on the line at
// the host's baud rate, and decodes what the MCU's TX pin sends back. No threads: the
// waits run the machine in emulated time.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "headkit/protocol/frame.hpp"
#include "headkit/protocol/messages.hpp"
#include "headkit/protocol/reliability.hpp"
#include "stm32emu/machine.hpp"

namespace headkit::stm32emu {

class HostLink {
 public:
  explicit HostLink(Machine& machine) : machine_(machine) {}

  // Sends a command; returns its sequence number.
  template <class M>
  uint16_t send_command(const M& m, uint8_t flags = 0) {
    const uint16_t seq = command_sequence_++;
    send(m, seq, flags);
    return seq;
  }
  template <class M>
  void send_setpoint(const M& m) {
    send(m, setpoint_sequence_++, 0);
  }
  // A command, then the machine runs until it is answered (true: acknowledged) or
  // `timeout_s` of emulated time passes.
  template <class M>
  bool call(const M& m, double timeout_s = kDefaultTimeout_s, uint8_t flags = 0) {
    const uint16_t seq = send_command(m, flags);
    return await_answer(seq, M::kId, timeout_s);
  }
  // The session's start: an identify request with the sync flag; true once the Identify
  // reply and the ack came back.
  bool handshake(uint32_t nonce = 1, double timeout_s = kDefaultTimeout_s);
  bool await_answer(uint16_t sequence, uint8_t message_id, double timeout_s);
  // The reason of the nak that answered `sequence`, if one did.
  std::optional<protocol::NakReason> nak_reason(uint16_t sequence) const;
  std::optional<protocol::Stats> request_stats(double timeout_s = kDefaultTimeout_s);
  // Decodes whatever the MCU sent since the last call.
  void poll();

  std::optional<protocol::Identify> identify;
  std::vector<protocol::Ack> acks;
  std::vector<protocol::Nak> naks;
  std::vector<protocol::Telemetry> telemetry;
  std::vector<protocol::FaultReport> faults;
  std::vector<protocol::PulseReport> pulses;
  std::vector<protocol::HomeReport> homings;
  std::optional<protocol::Stats> stats;
  // The stats frame's 24-bit stamp: the head's control time when it answered (the control
  // time of its latest tick, as the firmware stamps everything it sends).
  uint32_t stats_time_us = 0;
  const protocol::FrameCounters& counters() const { return decoder_.counters(); }
  static constexpr double kDefaultTimeout_s = 0.05;

 private:
  template <class M>
  void send(const M& m, uint16_t sequence, uint8_t flags) {
    uint8_t payload[protocol::kMaxPayloadSize] = {}, wire[protocol::kMaxWireSize] = {};
    const size_t n = protocol::encode_payload(m, payload);
    const uint32_t now_us = static_cast<uint32_t>(machine_.time_s() * 1e6);
    const size_t w = protocol::encode_frame({protocol::kProtocolVersion, M::kId, sequence, flags, now_us}, payload, n,
                                            wire, sizeof wire);
    machine_.wiring().host_send(wire, w, machine_.soc().now_fs());
  }

  Machine& machine_;
  protocol::FrameDecoder decoder_;
  uint16_t command_sequence_ = 1, setpoint_sequence_ = 1;
};

}  // namespace headkit::stm32emu
