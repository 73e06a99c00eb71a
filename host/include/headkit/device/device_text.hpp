// SPDX-License-Identifier: MIT
// Text the head sends (its firmware build, board and axis names: fixed-size fields of
// bytes) made safe to print, to put in JSON and to hand to Python: well-formed UTF-8 is
// kept; any other byte (a character cut at the field's end, a control character, stray
// bytes) becomes the four characters \xNN, so nothing is lost and nothing is invalid.
#pragma once

#include <cstddef>
#include <string>

namespace headkit::device {

// Up to the first NUL or `max_bytes`.
std::string device_text(const char* bytes, std::size_t max_bytes);

template <class T>
std::string device_text(const T& text) {
  return device_text(text.chars, sizeof text.chars);
}

}  // namespace headkit::device
