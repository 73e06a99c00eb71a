// SPDX-License-Identifier: MIT
// Framing: CRC-32C against its published check values, COBS round trips and edge cases,
// error detection (every single-bit error, every burst up to 32 bits), and the decoder's
// resynchronisation after garbage, truncation and oversize input.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "headkit/protocol/cobs.hpp"
#include "headkit/protocol/crc32c.hpp"
#include "headkit/protocol/frame.hpp"

namespace headkit::protocol {
namespace {

std::vector<uint8_t> bytes(const char* s) { return std::vector<uint8_t>(s, s + std::char_traits<char>::length(s)); }

TEST(Crc32c, PublishedCheckValues) {
  // The standard check value and the RFC 3720 (iSCSI) test vectors.
  const auto check = bytes("123456789");
  EXPECT_EQ(crc32c(check.data(), check.size()), 0xE3069283u);
  std::vector<uint8_t> zeros(32, 0x00), ones(32, 0xFF), up(32), down(32);
  for (int i = 0; i < 32; ++i) {
    up[i] = static_cast<uint8_t>(i);
    down[i] = static_cast<uint8_t>(31 - i);
  }
  EXPECT_EQ(crc32c(zeros.data(), 32), 0x8A9136AAu);
  EXPECT_EQ(crc32c(ones.data(), 32), 0x62A8AB43u);
  EXPECT_EQ(crc32c(up.data(), 32), 0x46DD794Eu);
  EXPECT_EQ(crc32c(down.data(), 32), 0x113FDB5Cu);
  EXPECT_EQ(crc32c(nullptr, 0), 0u);
  // Incremental equals whole.
  EXPECT_EQ(crc32c_update(crc32c(check.data(), 4), check.data() + 4, 5), 0xE3069283u);
  static constexpr uint8_t kCheck[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  static_assert(crc32c(kCheck, sizeof kCheck) == 0xE3069283u, "the CRC is constexpr");
}

TEST(Cobs, RoundTripsRandomFramesWithNoZeroOnTheWire) {
  std::mt19937_64 rng(1);
  for (int i = 0; i < 20000; ++i) {
    const size_t n = rng() % 600;
    std::vector<uint8_t> in(n);
    const int zero_odds = static_cast<int>(rng() % 4);  // from no zeros to many
    for (auto& b : in) {
      const bool zero = zero_odds && rng() % (4 * static_cast<size_t>(zero_odds)) == 0;
      b = zero ? 0 : static_cast<uint8_t>(rng());
    }
    std::vector<uint8_t> enc(cobs_max_encoded_size(n)), dec(n + 1);
    const size_t e = cobs_encode(in.data(), n, enc.data(), enc.size());
    ASSERT_GT(e, n);
    ASSERT_LE(e, cobs_max_encoded_size(n));
    for (size_t k = 0; k < e; ++k) ASSERT_NE(enc[k], 0) << "a zero inside the stuffed frame";
    const int32_t d = cobs_decode(enc.data(), e, dec.data(), dec.size());
    ASSERT_EQ(d, static_cast<int32_t>(n));
    ASSERT_TRUE(std::equal(in.begin(), in.end(), dec.begin()));
  }
}

TEST(Cobs, EdgeCases) {
  uint8_t out[300], back[300];
  // Empty, a lone zero, and runs of exactly 253, 254 and 255 non-zero bytes.
  EXPECT_EQ(cobs_encode(nullptr, 0, out, sizeof out), 1u);
  EXPECT_EQ(out[0], 1);
  const uint8_t zero = 0;
  EXPECT_EQ(cobs_encode(&zero, 1, out, sizeof out), 2u);
  EXPECT_EQ(cobs_decode(out, 2, back, sizeof back), 1);
  EXPECT_EQ(back[0], 0);
  for (size_t run : {253u, 254u, 255u}) {
    std::vector<uint8_t> in(run, 0x42);
    const size_t e = cobs_encode(in.data(), run, out, sizeof out);
    EXPECT_EQ(e, run + (run + 253) / 254) << run;  // 254, 255, 257
    EXPECT_EQ(cobs_decode(out, e, back, sizeof back), static_cast<int32_t>(run));
  }
  // Malformed: a code running past the end, a zero inside, too small an output.
  const uint8_t past_end[] = {5, 1, 2};
  EXPECT_EQ(cobs_decode(past_end, 3, back, sizeof back), -1);
  const uint8_t zero_inside[] = {3, 1, 0};
  EXPECT_EQ(cobs_decode(zero_inside, 3, back, sizeof back), -1);
  const uint8_t fine[] = {3, 1, 2};
  EXPECT_EQ(cobs_decode(fine, 3, back, 1), -1);
  EXPECT_EQ(cobs_encode(fine, 3, out, 3), 0u);  // capacity short
}

std::vector<uint8_t> wire_frame(const FrameHeader& h, const std::vector<uint8_t>& payload) {
  std::vector<uint8_t> wire(kMaxWireSize);
  const size_t n = encode_frame(h, payload.data(), payload.size(), wire.data(), wire.size());
  wire.resize(n);
  return wire;
}

// Feeds bytes; returns the frames delivered (payloads).
std::vector<std::vector<uint8_t>> feed(FrameDecoder& d, const std::vector<uint8_t>& stream) {
  std::vector<std::vector<uint8_t>> out;
  for (uint8_t b : stream) {
    if (d.push(b)) out.emplace_back(d.payload(), d.payload() + d.payload_size());
  }
  return out;
}

TEST(Frame, RoundTripsEveryPayloadSizeWithSevenBytesOfFramingBetweenTwoDelimiters) {
  std::mt19937_64 rng(2);
  FrameDecoder d;
  for (size_t n = 0; n <= kMaxPayloadSize; ++n) {
    std::vector<uint8_t> payload(n);
    for (auto& b : payload) b = static_cast<uint8_t>(rng());
    const FrameHeader h{kProtocolVersion, static_cast<uint8_t>(n), static_cast<uint16_t>(n * 257), 0x5, 0xDEADBEEFu};
    const auto wire = wire_frame(h, payload);
    ASSERT_EQ(wire.size(), kHeaderSize + n + kFramingOverhead) << n;
    ASSERT_EQ(wire.front(), 0);
    ASSERT_EQ(wire.back(), 0);
    const auto got = feed(d, wire);
    ASSERT_EQ(got.size(), 1u);
    ASSERT_EQ(got[0], payload);
    ASSERT_EQ(d.header().message_id, h.message_id);
    ASSERT_EQ(d.header().sequence, h.sequence);
    ASSERT_EQ(d.header().flags, h.flags);
    ASSERT_EQ(d.header().time_us, h.time_us & kTimeMask);  // 24 bits on the wire
  }
  EXPECT_EQ(kFramingOverhead, 7u);
  std::vector<uint8_t> too_big(kMaxPayloadSize + 1);
  uint8_t wire[kMaxWireSize + 8];
  EXPECT_EQ(encode_frame(FrameHeader{}, too_big.data(), too_big.size(), wire, sizeof wire), 0u);
}

// Issue 11, item 6: noise after the last delimiter was glued onto the next frame and cost
// it its CRC (the CLI's status failed 10 of 10 times under 200 B/s of noise). With a
// delimiter in front of every frame, noise between frames costs no frame.
TEST(Frame, NoiseBetweenFramesNeverCostsAFrame) {
  std::mt19937_64 rng(9);
  FrameDecoder d;
  int delivered = 0, sent = 0;
  for (int k = 0; k < 2000; ++k) {
    std::vector<uint8_t> noise(rng() % 40);
    for (auto& b : noise) b = static_cast<uint8_t>(1 + rng() % 255);  // the worst noise: no delimiter in it
    if (k % 3 == 0 && !noise.empty()) noise[rng() % noise.size()] = 0;
    delivered -= static_cast<int>(feed(d, noise).size());  // noise delivers nothing ...
    std::vector<uint8_t> payload(rng() % 60);
    for (auto& b : payload) b = static_cast<uint8_t>(rng());
    const auto got = feed(d, wire_frame({kProtocolVersion, 3, static_cast<uint16_t>(k), 0, 0}, payload));
    ++sent;
    delivered += static_cast<int>(got.size());
    ASSERT_EQ(got.size(), 1u) << "frame " << k << " after " << noise.size() << " bytes of noise";
    ASSERT_EQ(got[0], payload);
  }
  EXPECT_EQ(delivered, sent);
  EXPECT_GT(d.counters().bad_crc + d.counters().bad_stuffing + d.counters().too_short, 1000u);
}

TEST(Frame, EverySingleBitErrorIsDetected) {
  const std::vector<uint8_t> payload = {1, 2, 3, 0, 0, 250, 7, 8, 9, 10, 11, 12, 0, 14};
  const auto wire = wire_frame({kProtocolVersion, 9, 77, 0, 123456}, payload);
  for (size_t byte = 0; byte + 1 < wire.size(); ++byte) {
    for (int bit = 0; bit < 8; ++bit) {
      auto bad = wire;
      bad[byte] ^= static_cast<uint8_t>(1u << bit);
      FrameDecoder d;
      const auto got = feed(d, bad);
      // A flipped bit may turn into a delimiter and split the frame; nothing corrupted
      // may come out either way.
      for (const auto& g : got) ASSERT_EQ(g, payload) << byte << ":" << bit;
      ASSERT_TRUE(got.empty()) << "accepted a frame with bit " << bit << " of byte " << byte << " flipped";
    }
  }
}

TEST(Frame, EveryBurstUpToThirtyTwoBitsInTheProtectedBytesIsDetected) {
  // The CRC guarantees every burst of <= 32 bits over header, payload and CRC. Check it
  // on the unstuffed frame (COBS changes where bits sit) at every offset and length, with
  // random burst contents whose first and last bits are set.
  std::mt19937_64 rng(3);
  std::vector<uint8_t> frame(60);
  for (auto& b : frame) b = static_cast<uint8_t>(rng());
  const size_t body = frame.size() - 4;
  const uint32_t crc = crc32c(frame.data(), body);
  for (int i = 0; i < 4; ++i) frame[body + i] = static_cast<uint8_t>(crc >> (8 * i));
  const size_t total_bits = frame.size() * 8;
  for (int length = 1; length <= 32; ++length) {
    for (size_t start = 0; start + length <= total_bits; ++start) {
      for (int trial = 0; trial < 4; ++trial) {
        uint64_t pattern = rng() | 1ull | (1ull << (length - 1));
        if (length < 64) pattern &= (1ull << length) - 1;
        auto bad = frame;
        for (int k = 0; k < length; ++k) {
          if (pattern >> k & 1) bad[(start + k) / 8] ^= static_cast<uint8_t>(1u << ((start + k) % 8));
        }
        uint32_t got_crc = 0;
        for (int i = 0; i < 4; ++i) got_crc |= uint32_t{bad[body + i]} << (8 * i);
        ASSERT_NE(crc32c(bad.data(), body), got_crc) << "burst of " << length << " at bit " << start;
      }
    }
  }
}

TEST(Frame, DecoderResynchronisesAfterGarbageTruncationAndOversize) {
  std::mt19937_64 rng(4);
  const std::vector<uint8_t> payload = {10, 20, 30, 0, 40};
  const auto good = wire_frame({kProtocolVersion, 3, 1, 0, 0}, payload);
  std::vector<uint8_t> stream;
  // 64 KiB of random garbage, then a good frame.
  for (int i = 0; i < 65536; ++i) stream.push_back(static_cast<uint8_t>(rng()));
  stream.push_back(0);
  stream.insert(stream.end(), good.begin(), good.end());
  // A truncated frame (its delimiter lost: it runs into the next), then a good one.
  stream.insert(stream.end(), good.begin(), good.begin() + 6);
  stream.push_back(0);
  stream.insert(stream.end(), good.begin(), good.end());
  // An oversize run of non-zero bytes, then a good frame.
  stream.insert(stream.end(), 1000, 0x55);
  stream.push_back(0);
  stream.insert(stream.end(), good.begin(), good.end());
  // A frame of another protocol version.
  const auto other = wire_frame({kProtocolVersion + 1, 3, 1, 0, 0}, payload);
  stream.insert(stream.end(), other.begin(), other.end());
  stream.insert(stream.end(), good.begin(), good.end());

  FrameDecoder d;
  const auto got = feed(d, stream);
  ASSERT_EQ(got.size(), 4u);
  for (const auto& g : got) EXPECT_EQ(g, payload);
  const FrameCounters& c = d.counters();
  EXPECT_EQ(c.frames, 4u);
  EXPECT_GE(c.too_long, 1u);
  EXPECT_EQ(c.bad_version, 1u);
  EXPECT_GT(c.bad_crc + c.bad_stuffing + c.too_short, 0u);
  EXPECT_GT(c.bytes_dropped, 65536u);
}

TEST(Frame, RandomCorruptionIsNeverAccepted) {
  // Random frames with random byte damage at a high rate: every frame that comes out is
  // one that went in, unchanged.
  std::mt19937_64 rng(5);
  FrameDecoder d;
  int delivered = 0;
  for (int i = 0; i < 20000; ++i) {
    std::vector<uint8_t> payload(rng() % 64);
    for (auto& b : payload) b = static_cast<uint8_t>(rng());
    auto wire = wire_frame({kProtocolVersion, 1, static_cast<uint16_t>(i), 0, 0}, payload);
    const bool damage = rng() % 2;
    if (damage) wire[rng() % (wire.size() - 1)] ^= static_cast<uint8_t>(1 + rng() % 255);
    bool got = false;
    for (uint8_t b : wire) {
      if (d.push(b)) {
        ASSERT_EQ(std::vector<uint8_t>(d.payload(), d.payload() + d.payload_size()), payload);
        ASSERT_EQ(d.header().sequence, static_cast<uint16_t>(i));
        got = true;
      }
    }
    delivered += got;
    if (!damage) {
      ASSERT_TRUE(got);
    }
  }
  EXPECT_GT(delivered, 9000);
}

}  // namespace
}  // namespace headkit::protocol
