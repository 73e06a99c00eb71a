// SPDX-License-Identifier: MIT
#include "headkit/device/device_text.hpp"

#include <cstdint>
#include <cstdio>

namespace headkit::device {
namespace {

// The length of the well-formed UTF-8 sequence at s (RFC 3629: no overlong forms, no
// surrogates, nothing past U+10FFFF), or 0.
std::size_t utf8_sequence(const unsigned char* s, std::size_t left) {
  const unsigned char c = s[0];
  if (c >= 0x20 && c < 0x7F) return 1;
  std::size_t n = 0;
  unsigned char lo = 0x80, hi = 0xBF;  // the second byte's range
  if (c >= 0xC2 && c <= 0xDF) {
    n = 2;
  } else if (c >= 0xE0 && c <= 0xEF) {
    n = 3;
    if (c == 0xE0) lo = 0xA0;
    if (c == 0xED) hi = 0x9F;
  } else if (c >= 0xF0 && c <= 0xF4) {
    n = 4;
    if (c == 0xF0) lo = 0x90;
    if (c == 0xF4) hi = 0x8F;
  } else {
    return 0;
  }
  if (left < n || s[1] < lo || s[1] > hi) return 0;
  for (std::size_t i = 2; i < n; ++i) {
    if (s[i] < 0x80 || s[i] > 0xBF) return 0;
  }
  return n;
}

}  // namespace

std::string device_text(const char* bytes, std::size_t max_bytes) {
  std::size_t size = 0;
  while (size < max_bytes && bytes[size] != 0) ++size;
  const auto* s = reinterpret_cast<const unsigned char*>(bytes);
  std::string out;
  for (std::size_t i = 0; i < size;) {
    const std::size_t n = utf8_sequence(s + i, size - i);
    if (n == 0) {
      char escaped[5];
      std::snprintf(escaped, sizeof escaped, "\\x%02X", s[i]);
      out += escaped;
      ++i;
    } else {
      out.append(bytes + i, n);
      i += n;
    }
  }
  return out;
}

}  // namespace headkit::device
