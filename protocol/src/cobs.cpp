// SPDX-License-Identifier: MIT
#include "headkit/protocol/cobs.hpp"

namespace headkit::protocol {

size_t cobs_encode(const uint8_t* in, size_t size, uint8_t* out, size_t capacity) {
  if (capacity < cobs_max_encoded_size(size)) return 0;
  size_t code_at = 0;  // where the current block's code byte goes
  size_t o = 1;
  uint8_t code = 1;
  for (size_t i = 0; i < size; ++i) {
    if (in[i] == 0) {
      out[code_at] = code;
      code_at = o++;
      code = 1;
    } else {
      out[o++] = in[i];
      if (++code == 0xFF) {  // a full block of 254 non-zero bytes
        out[code_at] = code;
        if (i + 1 == size) return o;  // input ends on a full block: no empty block after it
        code_at = o++;
        code = 1;
      }
    }
  }
  out[code_at] = code;
  return o;
}

int32_t cobs_decode(const uint8_t* in, size_t size, uint8_t* out, size_t capacity) {
  size_t i = 0, o = 0;
  while (i < size) {
    const uint8_t code = in[i++];
    if (code == 0) return -1;
    const size_t run = code - 1u;
    if (i + run > size || o + run > capacity) return -1;
    for (size_t k = 0; k < run; ++k) {
      if (in[i] == 0) return -1;
      out[o++] = in[i++];
    }
    // A code below 0xFF stands for a zero after its run, except at the very end.
    if (code != 0xFF && i < size) {
      if (o >= capacity) return -1;
      out[o++] = 0;
    }
  }
  return static_cast<int32_t>(o);
}

}  // namespace headkit::protocol
