// SPDX-License-Identifier: MIT
// One frame on the wire:
//   0x00 COBS( header(7) | payload(0..243) | CRC-32C(4) ) 0x00
// Every frame starts and ends with the delimiter (COBS framing as commonly deployed), so
// line noise between frames is a frame of its own that fails its CRC, never glued onto
// the next; back-to-back frames share nothing but cost one byte more each.
// header: version (high nibble) and flags (low nibble) in one byte, message id u8,
// sequence u16, the sender's clock in microseconds u24 (wraps every 16.8 s; the host
// unwraps it), little-endian. The CRC covers header and payload. A frame is at most 254
// bytes before stuffing, so COBS adds exactly one byte: 7 bytes of framing (stuffing,
// two delimiters, CRC) on top of the 7-byte header, which keeps three axes of telemetry at
// 1 kHz under half of a 921600-baud link. Freestanding, no allocation.
#pragma once

#include <stddef.h>
#include <stdint.h>

namespace headkit::protocol {

// 2 since issue 11: the leading delimiter, and acks and naks carrying the session nonce.
inline constexpr uint8_t kProtocolVersion = 2;
inline constexpr size_t kHeaderSize = 7;
inline constexpr size_t kCrcSize = 4;
inline constexpr size_t kMaxFrameSize = 254;  // header + payload + CRC, before stuffing
inline constexpr size_t kMaxPayloadSize = kMaxFrameSize - kHeaderSize - kCrcSize;  // 243
inline constexpr size_t kMaxWireSize = kMaxFrameSize + 3;                          // + COBS code byte + two delimiters
inline constexpr size_t kFramingOverhead = 1 + 2 + kCrcSize;

struct FrameHeader {
  uint8_t version = kProtocolVersion;  // 4 bits on the wire
  uint8_t message_id = 0;
  uint16_t sequence = 0;
  uint8_t flags = 0;     // 4 bits on the wire
  uint32_t time_us = 0;  // 24 bits on the wire
};
inline constexpr uint32_t kTimeMask = 0xFFFFFFu;
// How far the 24-bit stamp `stamp` lies from the full clock reading `reference_us`: the
// nearest way round the 16.8 s wrap, within +-8.4 s.
constexpr int32_t time_offset_us(uint32_t stamp, uint32_t reference_us) {
  const uint32_t d = (stamp - reference_us) & kTimeMask;
  return d >= (kTimeMask + 1) / 2 ? static_cast<int32_t>(d) - static_cast<int32_t>(kTimeMask + 1)
                                  : static_cast<int32_t>(d);
}

// Header and payload to wire bytes, delimiter included. Returns the byte count, or 0 if
// the payload is longer than kMaxPayloadSize or `capacity` is short.
size_t encode_frame(const FrameHeader& header, const uint8_t* payload, size_t payload_size, uint8_t* wire,
                    size_t capacity);

enum class FrameError : uint8_t { none, too_long, bad_stuffing, too_short, bad_crc, bad_version };

// Counts of what a decoder saw, for the link statistics.
struct FrameCounters {
  uint32_t frames = 0;        // good frames delivered
  uint32_t too_long = 0;      // more than kMaxWireSize bytes before a delimiter
  uint32_t bad_stuffing = 0;  // malformed COBS
  uint32_t too_short = 0;     // shorter than header + CRC
  uint32_t bad_crc = 0;
  uint32_t bad_version = 0;    // good CRC, another protocol version: dropped
  uint32_t bytes_dropped = 0;  // bytes of every rejected frame
};

// Byte-at-a-time receiver: feed every byte from the line; after push() returns true the
// frame's header and payload are valid until the next push(). Any garbage, truncation or
// corruption is dropped and counted, and decoding restarts at the next delimiter.
class FrameDecoder {
 public:
  bool push(uint8_t byte);

  const FrameHeader& header() const { return header_; }
  const uint8_t* payload() const { return decoded_ + kHeaderSize; }
  size_t payload_size() const { return payload_size_; }
  FrameError last_error() const { return last_error_; }
  // A frame of another protocol version (its CRC good) came in since the last call: its
  // header, as far as this version reads it (the version nibble is in the same place in
  // every version), so the receiver can say which version the other end speaks.
  bool take_foreign_frame(FrameHeader& header) {
    if (!foreign_pending_) return false;
    foreign_pending_ = false;
    header = foreign_header_;
    return true;
  }
  const FrameCounters& counters() const { return counters_; }

 private:
  bool finish_frame();
  void reject(FrameError error);

  uint8_t wire_[kMaxWireSize] = {};
  uint8_t decoded_[kMaxFrameSize] = {};
  size_t wire_size_ = 0;
  bool overflowed_ = false;
  FrameHeader header_;
  FrameHeader foreign_header_;
  bool foreign_pending_ = false;
  size_t payload_size_ = 0;
  FrameError last_error_ = FrameError::none;
  FrameCounters counters_;
};

}  // namespace headkit::protocol
