// SPDX-License-Identifier: MIT
// A byte stream of the headkit protocol (a capture of either direction of the link) as
// text: one line per frame with its header and its message's fields, and a summary of
// what was rejected (headkit-framedump; the golden traces are checked through it).
// Single-threaded; never throws on any input.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "headkit/protocol/frame.hpp"

namespace headkit::device {

class FrameDump {
 public:
  // Takes one byte; when it completes a frame, that frame's line (no newline).
  std::optional<std::string> push(uint8_t byte);
  // "frames N  rejected: crc ..., ...; bytes dropped N".
  std::string summary() const;

 private:
  protocol::FrameDecoder decoder_;
};

}  // namespace headkit::device
