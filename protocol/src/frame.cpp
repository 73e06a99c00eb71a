// SPDX-License-Identifier: MIT
#include "headkit/protocol/frame.hpp"

#include "headkit/protocol/cobs.hpp"
#include "headkit/protocol/crc32c.hpp"

namespace headkit::protocol {
namespace {

void put_u16(uint8_t* p, uint16_t v) {
  p[0] = static_cast<uint8_t>(v);
  p[1] = static_cast<uint8_t>(v >> 8);
}
void put_u32(uint8_t* p, uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<uint8_t>(v >> (8 * i));
}
void put_u24(uint8_t* p, uint32_t v) {
  for (int i = 0; i < 3; ++i) p[i] = static_cast<uint8_t>(v >> (8 * i));
}
uint32_t get_u24(const uint8_t* p) { return uint32_t{p[0]} | (uint32_t{p[1]} << 8) | (uint32_t{p[2]} << 16); }
uint16_t get_u16(const uint8_t* p) { return static_cast<uint16_t>(p[0] | (p[1] << 8)); }
uint32_t get_u32(const uint8_t* p) {
  return uint32_t{p[0]} | (uint32_t{p[1]} << 8) | (uint32_t{p[2]} << 16) | (uint32_t{p[3]} << 24);
}

}  // namespace

size_t encode_frame(const FrameHeader& h, const uint8_t* payload, size_t payload_size, uint8_t* wire, size_t capacity) {
  if (payload_size > kMaxPayloadSize) return 0;
  uint8_t raw[kMaxFrameSize];
  raw[0] = static_cast<uint8_t>((h.version << 4) | (h.flags & 0x0F));
  raw[1] = h.message_id;
  put_u16(raw + 2, h.sequence);
  put_u24(raw + 4, h.time_us & kTimeMask);
  for (size_t i = 0; i < payload_size; ++i) raw[kHeaderSize + i] = payload[i];
  const size_t body = kHeaderSize + payload_size;
  put_u32(raw + body, crc32c(raw, body));
  if (capacity < 2) return 0;
  wire[0] = 0;
  const size_t stuffed = cobs_encode(raw, body + kCrcSize, wire + 1, capacity - 2);
  if (stuffed == 0) return 0;
  wire[stuffed + 1] = 0;
  return stuffed + 2;
}

void FrameDecoder::reject(FrameError error) {
  last_error_ = error;
  switch (error) {
    case FrameError::too_long: ++counters_.too_long; break;
    case FrameError::bad_stuffing: ++counters_.bad_stuffing; break;
    case FrameError::too_short: ++counters_.too_short; break;
    case FrameError::bad_crc: ++counters_.bad_crc; break;
    case FrameError::bad_version: ++counters_.bad_version; break;
    case FrameError::none: break;
  }
}

bool FrameDecoder::finish_frame() {
  const int32_t n = cobs_decode(wire_, wire_size_, decoded_, sizeof decoded_);
  if (n < 0) {
    reject(FrameError::bad_stuffing);
    return false;
  }
  const size_t size = static_cast<size_t>(n);
  if (size < kHeaderSize + kCrcSize) {
    reject(FrameError::too_short);
    return false;
  }
  const size_t body = size - kCrcSize;
  if (crc32c(decoded_, body) != get_u32(decoded_ + body)) {
    reject(FrameError::bad_crc);
    return false;
  }
  const uint8_t version = static_cast<uint8_t>(decoded_[0] >> 4);
  const FrameHeader header{version, decoded_[1], get_u16(decoded_ + 2), static_cast<uint8_t>(decoded_[0] & 0x0F),
                           get_u24(decoded_ + 4)};
  if (version != kProtocolVersion) {
    reject(FrameError::bad_version);
    foreign_header_ = header;
    foreign_pending_ = true;
    return false;
  }
  header_ = header;
  payload_size_ = body - kHeaderSize;
  last_error_ = FrameError::none;
  ++counters_.frames;
  return true;
}

bool FrameDecoder::push(uint8_t byte) {
  if (byte != 0) {
    if (wire_size_ < sizeof wire_) {
      wire_[wire_size_++] = byte;
    } else {
      overflowed_ = true;  // keep counting what we drop until the delimiter
      ++counters_.bytes_dropped;
    }
    return false;
  }
  // A delimiter: decide on what came before it. Empty frames are idle fill.
  const size_t size = wire_size_;
  const bool overflowed = overflowed_;
  wire_size_ = 0;
  overflowed_ = false;
  if (size == 0 && !overflowed) return false;
  if (overflowed) {
    reject(FrameError::too_long);
    counters_.bytes_dropped += static_cast<uint32_t>(size);
    return false;
  }
  wire_size_ = size;
  const bool ok = finish_frame();
  wire_size_ = 0;
  if (!ok) counters_.bytes_dropped += static_cast<uint32_t>(size + 1);
  return ok;
}

}  // namespace headkit::protocol
