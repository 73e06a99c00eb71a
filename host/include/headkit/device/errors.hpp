// SPDX-License-Identifier: MIT
// Every error the device client (Session, HeadClient, the transports) throws, in one
// place. All derive from DeviceError, itself a headkit::Error, so a program can catch
// "anything the head or its link did" apart from its own bad arguments (InvalidArgument,
// which the device client still throws for a value it refuses before sending anything).
// Each message names what was wrong and with what value.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "headkit/error.hpp"
#include "headkit/protocol/head_state.hpp"
#include "headkit/protocol/messages.hpp"

namespace headkit::device {

// Base of everything the head, its port or its link did wrong.
class DeviceError : public Error {
 public:
  using Error::Error;
};

// The port could not be opened or configured: it does not exist, is busy, is not a
// terminal, or this user may not open it. os_reason() is the operating system's (or
// libserialport's) own words; os_error() the errno, 0 when there is none.
class PortUnavailable : public DeviceError {
 public:
  PortUnavailable(const std::string& port, const std::string& os_reason, int os_error = 0)
      : DeviceError("cannot open " + port + ": " + os_reason),
        port_(port),
        os_reason_(os_reason),
        os_error_(os_error) {}
  const std::string& port() const { return port_; }
  const std::string& os_reason() const { return os_reason_; }
  int os_error() const { return os_error_; }

 private:
  std::string port_, os_reason_;
  int os_error_;
};

// The device went away (unplugged, the simulator exited) or the port failed.
class DeviceLost : public DeviceError {
 public:
  using DeviceError::DeviceError;
};

// Another host started its own session with the head (another nonce) after this one:
// nothing this session sends is its own any more. reconnect() takes the head back.
class SessionTakenOver : public DeviceLost {
 public:
  using DeviceLost::DeviceLost;
};

// The firmware refused a command; reason() says why.
class CommandRefused : public DeviceError {
 public:
  CommandRefused(const std::string& what, protocol::NakReason reason) : DeviceError(what), reason_(reason) {}
  protocol::NakReason reason() const { return reason_; }

 private:
  protocol::NakReason reason_;
};

// The head's geometry or camera is not the host's (GeometryAgreement::describe names
// each key): pixel fixation (look) is refused until they agree, by a push of the host's
// (HeadClient::push_geometry, `headkit config push-geometry`) or the host taking the
// head's. Thrown before anything is sent, or when the head itself refused a pixel target
// sent for a geometry it no longer has.
class GeometryMismatch : public DeviceError {
 public:
  using DeviceError::DeviceError;
};

// No answer within the timeout, retransmissions included.
class DeviceTimeout : public DeviceError {
 public:
  using DeviceError::DeviceError;
};

// The link ran so far behind that the firmware refused streamed targets as too late to
// follow (FaultCode::target_late): what was measured over it says nothing of the head.
// refused() targets were refused; behind_ms() is how late the last of them was.
class LinkBehind : public DeviceError {
 public:
  explicit LinkBehind(const std::string& what, uint32_t refused = 0, double behind_ms = 0)
      : DeviceError(what), refused_(refused), behind_ms_(behind_ms) {}
  uint32_t refused() const { return refused_; }
  double behind_ms() const { return behind_ms_; }

 private:
  uint32_t refused_;
  double behind_ms_;
};

// The head answered a command as if it were another (its ack or nak names another
// message), or speaks another protocol version: not firmware this host can trust to have
// done what was asked.
class ProtocolError : public DeviceError {
 public:
  using DeviceError::DeviceError;
};

// One axis as a DeviceFault found it: its state, and the fault codes the firmware
// reported for it since the last enable (events such as target_rejected left out: they
// refuse one target, they do not stop an axis).
struct AxisFault {
  protocol::AxisState state = protocol::AxisState::disabled;
  std::vector<protocol::FaultCode> codes;
};

// The head is faulted, e-stopped or disabled when asked to move, or did not reach the
// state it was asked for in time. what() names every axis's state and the fault flags;
// axes() has them per axis (alt, az_left, az_right), codes() the head's fault flags.
class DeviceFault : public DeviceError {
 public:
  DeviceFault(const std::string& what, std::array<AxisFault, protocol::kAxes> axes,
              std::vector<protocol::FaultCode> codes)
      : DeviceError(what), axes_(std::move(axes)), codes_(std::move(codes)) {
    for (const auto c : codes_) names_.emplace_back(protocol::fault_name(static_cast<uint8_t>(c)));
  }
  const std::array<AxisFault, protocol::kAxes>& axes() const { return axes_; }
  const std::vector<protocol::FaultCode>& codes() const { return codes_; }
  // codes() by name ("stall", "estop", ...).
  const std::vector<std::string>& faults() const { return names_; }

 private:
  std::array<AxisFault, protocol::kAxes> axes_;
  std::vector<protocol::FaultCode> codes_;
  std::vector<std::string> names_;
};

}  // namespace headkit::device
