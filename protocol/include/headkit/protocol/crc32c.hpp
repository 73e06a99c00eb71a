// SPDX-License-Identifier: MIT
// CRC-32C (Castagnoli, reflected polynomial 0x82F63B78), chosen from Koopman's tables for
// the protocol's frames of at most 254 bytes: Hamming distance 6 up to 5243 data bits, so
// every error of up to 5 bits in a frame is detected, and every burst up to 32 bits.
// Check value (CRC of "123456789"): 0xE3069283. Freestanding, constexpr.
#pragma once

#include <stddef.h>
#include <stdint.h>

namespace headkit::protocol {

namespace detail {
struct Crc32cTable {
  uint32_t entry[256];
};
constexpr Crc32cTable make_crc32c_table() {
  Crc32cTable t{};
  for (uint32_t i = 0; i < 256; ++i) {
    uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? (c >> 1) ^ 0x82F63B78u : c >> 1;
    t.entry[i] = c;
  }
  return t;
}
inline constexpr Crc32cTable kCrc32cTable = make_crc32c_table();
}  // namespace detail

// Continues a CRC over more bytes: crc32c_update(crc32c_update(0, a), b) == crc32c(a + b).
constexpr uint32_t crc32c_update(uint32_t crc, const uint8_t* data, size_t size) {
  uint32_t c = ~crc;
  for (size_t i = 0; i < size; ++i) c = detail::kCrc32cTable.entry[(c ^ data[i]) & 0xFFu] ^ (c >> 8);
  return ~c;
}
constexpr uint32_t crc32c(const uint8_t* data, size_t size) { return crc32c_update(0, data, size); }

}  // namespace headkit::protocol
