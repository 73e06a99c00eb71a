// SPDX-License-Identifier: MIT
// Consistent Overhead Byte Stuffing with a 0x00 delimiter: a frame of up to 254 bytes
// costs exactly one byte of stuffing plus the delimiter, and a receiver always
// resynchronises at the next 0x00 whatever came before. Freestanding, no allocation.
#pragma once

#include <stddef.h>
#include <stdint.h>

namespace headkit::protocol {

// Worst-case encoded size of n bytes, without the delimiter: one code byte per started
// block of 254 (a frame of up to 254 bytes costs exactly one).
constexpr size_t cobs_max_encoded_size(size_t n) { return n == 0 ? 1 : n + (n + 253) / 254; }

// Encodes `in` into `out` (no delimiter written). Returns the encoded size, or 0 if
// `capacity` is too small.
size_t cobs_encode(const uint8_t* in, size_t size, uint8_t* out, size_t capacity);

// Decodes one frame's bytes (between delimiters, without them). Returns the decoded size,
// or -1 for a malformed encoding (a zero byte inside, a code running past the end) or an
// output too small.
int32_t cobs_decode(const uint8_t* in, size_t size, uint8_t* out, size_t capacity);

}  // namespace headkit::protocol
