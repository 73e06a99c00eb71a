// SPDX-License-Identifier: MIT
// Byte transports to a head controller: real serial ports through libserialport
// (enumeration with USB VID/PID, description, manufacturer, serial number; baud rate; flow
// control) and, because libserialport will not open pseudo-terminals, POSIX termios for
// ptys (the simulator and the QEMU image serve the protocol on one).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "headkit/device/errors.hpp"

namespace headkit::device {

class Transport {
 public:
  virtual ~Transport() = default;
  // Up to `size` bytes, waiting at most timeout_ms; 0 on timeout. Throws DeviceLost.
  virtual std::size_t read(uint8_t* buffer, std::size_t size, int timeout_ms) = 0;
  // All of the bytes, or DeviceLost.
  virtual void write(const uint8_t* bytes, std::size_t size) = 0;
  virtual const std::string& name() const = 0;
};

struct PortInfo {
  std::string name;
  std::string description;
  std::string manufacturer;
  std::string serial_number;
  int usb_vid = -1, usb_pid = -1;  // -1 when not a USB port
};

enum class FlowControl { none, rts_cts, xon_xoff };

// The serial ports libserialport sees (ptys are not among them).
std::vector<PortInfo> list_ports();

// A real serial port through libserialport. Throws PortUnavailable naming the port and
// libserialport's reason when it cannot be opened or configured.
std::unique_ptr<Transport> open_serial_port(const std::string& name, int baud = 921600,
                                            FlowControl flow = FlowControl::none);

// A tty through termios: for pseudo-terminals (/dev/pts/N), or any tty. Throws
// PortUnavailable (with the OS's reason and errno) when it cannot be opened or is not a
// terminal; InvalidArgument for a baud rate termios has no speed for.
std::unique_ptr<Transport> open_tty(const std::string& path, int baud = 921600);

// /dev/pts/* (and anything libserialport does not list) through termios, the rest
// through libserialport.
std::unique_ptr<Transport> open_port(const std::string& name, int baud = 921600);

}  // namespace headkit::device
