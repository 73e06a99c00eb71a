// A host's command sender and a firmware-side receiver in one process, joined by a
// simulated 921600-baud link that drops, duplicates, delays (reorders), truncates and
// bit-flips frames and injects random garbage. Every command must execute exactly once,
// in order and unaltered; no corrupted frame may be accepted; throughput is measured.
#include <gtest/gtest.h>

#include <cstdio>
#include <map>
#include <random>
#include <vector>

#include "headkit/protocol/frame.hpp"
#include "headkit/protocol/messages.hpp"
#include "headkit/protocol/reliability.hpp"

namespace headkit::protocol {
namespace {

struct Faults {
  double bit_error_rate = 0;
  double drop = 0, duplicate = 0, truncate = 0, garbage = 0;
  uint32_t max_jitter_us = 0;
};

// One direction of the link: frames serialised at 921600 baud (10 bits a byte), then
// delivered after a latency and a random jitter (which reorders them), with faults.
class Pipe {
 public:
  Pipe(Faults f, uint64_t seed) : faults_(f), rng_(seed) {}

  void send(uint64_t now_us, std::vector<uint8_t> bytes) {
    if (chance(faults_.drop)) return;
    if (chance(faults_.truncate)) bytes.resize(rng_() % bytes.size());
    if (faults_.bit_error_rate > 0) {
      std::geometric_distribution<uint64_t> gap(faults_.bit_error_rate);
      for (uint64_t bit = gap(rng_); bit < bytes.size() * 8; bit += 1 + gap(rng_)) {
        bytes[bit / 8] ^= static_cast<uint8_t>(1u << (bit % 8));
      }
    }
    if (chance(faults_.garbage)) {
      std::vector<uint8_t> junk(rng_() % 64);
      for (auto& b : junk) b = static_cast<uint8_t>(rng_());
      bytes.insert(bytes.begin(), junk.begin(), junk.end());
    }
    const uint64_t start = std::max(now_us, busy_until_us_);
    busy_until_us_ = start + bytes.size() * 10'000'000 / 921'600;
    const uint64_t arrive = busy_until_us_ + 200 + (faults_.max_jitter_us ? rng_() % faults_.max_jitter_us : 0);
    bytes_sent_ += bytes.size();
    if (chance(faults_.duplicate)) in_flight_.emplace(arrive + 300, bytes);
    in_flight_.emplace(arrive, std::move(bytes));
  }

  template <class OnByte>
  void deliver(uint64_t now_us, OnByte&& on_byte) {
    while (!in_flight_.empty() && in_flight_.begin()->first <= now_us) {
      const std::vector<uint8_t> bytes = std::move(in_flight_.begin()->second);
      in_flight_.erase(in_flight_.begin());
      for (uint8_t b : bytes) on_byte(b);
    }
  }

  uint64_t bytes_sent() const { return bytes_sent_; }

 private:
  bool chance(double p) { return p > 0 && std::uniform_real_distribution<double>(0, 1)(rng_) < p; }
  Faults faults_;
  std::mt19937_64 rng_;
  uint64_t busy_until_us_ = 0, bytes_sent_ = 0;
  std::multimap<uint64_t, std::vector<uint8_t>> in_flight_;
};

template <class M>
std::vector<uint8_t> frame_of(const M& m, uint16_t sequence, uint8_t flags = 0) {
  uint8_t payload[kMaxPayloadSize], wire[kMaxWireSize];
  const size_t n = encode_payload(m, payload);
  const size_t w = encode_frame({kProtocolVersion, M::kId, sequence, flags, 0}, payload, n, wire, sizeof wire);
  return std::vector<uint8_t>(wire, wire + w);
}

struct Executed {
  uint16_t sequence;
  std::vector<uint8_t> payload;
};

// The firmware side: runs commands in order exactly once, answers duplicates from cache.
struct FirmwareSide {
  FrameDecoder rx;
  using Receiver = CommandReceiver<32, 8>;
  Receiver commands;
  SetpointFilter setpoints;
  std::vector<Executed> executed;
  uint16_t reply_sequence = 0, telemetry_sequence = 0;
  uint32_t setpoints_applied = 0;

  void on_byte(uint8_t b, Pipe& to_host, uint64_t now) {
    if (!rx.push(b)) return;
    const FrameHeader& h = rx.header();
    if (h.message_id == AxisTargets::kId) {
      AxisTargets t;
      if (decode_payload(rx.payload(), rx.payload_size(), t) == DecodeError::none && setpoints.accept(h.sequence)) {
        ++setpoints_applied;
      }
      return;
    }
    bool is_command = false;
    dispatch_id(h.message_id, [&](auto tag) { is_command = decltype(tag)::Message::kTraffic == Traffic::command; });
    if (!is_command) return;
    auto ask_for_gap = [&] {
      Nak gap;
      gap.sequence = commands.expected();
      gap.reason = static_cast<uint8_t>(NakReason::resend);
      to_host.send(now, frame_of(gap, reply_sequence++));
    };
    auto execute = [&](uint16_t sequence, uint8_t message_id, const uint8_t* payload, size_t size) {
      Ack ack;
      ack.sequence = sequence;
      ack.message_id = message_id;
      uint8_t reply[16];
      const size_t n = encode_payload(ack, reply);
      executed.push_back({sequence, std::vector<uint8_t>(payload, payload + size)});
      commands.record_reply(sequence, Ack::kId, reply, n);
      to_host.send(now, frame_of(ack, reply_sequence++));
    };
    switch (commands.classify(h.sequence, h.flags)) {
      case Receiver::Verdict::execute:
        execute(h.sequence, h.message_id, rx.payload(), rx.payload_size());
        // Commands held behind the gap this one filled run now, in order.
        while (const auto* held = commands.next_held()) {
          execute(held->sequence, held->message_id, held->payload, held->size);
        }
        if (commands.behind()) ask_for_gap();
        break;
      case Receiver::Verdict::held:
        commands.hold(h.sequence, h.message_id, rx.payload(), rx.payload_size());
        ask_for_gap();
        break;
      case Receiver::Verdict::out_of_order:
        ask_for_gap();
        break;
      case Receiver::Verdict::duplicate: {
        const auto* r = commands.cached(h.sequence);
        uint8_t wire[kMaxWireSize];
        const size_t w = encode_frame({kProtocolVersion, r->message_id, reply_sequence++, 0, 0}, r->payload, r->size,
                                      wire, sizeof wire);
        to_host.send(now, std::vector<uint8_t>(wire, wire + w));
        break;
      }
      default:
        break;
    }
  }
};

struct Result {
  double commands_per_s;
  uint32_t retransmissions;
  uint32_t rejected_frames;
  uint64_t sim_ms;
};

Result run_link(Faults faults, int commands, uint64_t seed) {
  Pipe to_fw(faults, seed), to_host(faults, seed + 1);
  FirmwareSide fw;
  FrameDecoder host_rx;
  CommandSender<8> sender(100000, static_cast<uint16_t>(seed * 7919));
  std::map<uint16_t, std::vector<uint8_t>> sent;  // sequence -> payload queued
  std::vector<uint16_t> order;
  std::mt19937_64 rng(seed + 2);
  int queued = 0, done = 0;
  uint16_t setpoint_sequence = 0;

  // 64 KiB of garbage on the line before anything else.
  std::vector<uint8_t> garbage(65536);
  for (auto& b : garbage) b = static_cast<uint8_t>(rng());
  to_fw.send(0, garbage);

  auto on_done = [&](uint16_t, uint8_t, CommandSender<8>::Outcome outcome, uint8_t) {
    EXPECT_EQ(outcome, CommandSender<8>::Outcome::acked);
    ++done;
  };
  // The handshake: one synced identify request, alone, before the rest.
  const int32_t first = sender.queue(IdentifyRequest::kId, nullptr, 0, true);
  sent[static_cast<uint16_t>(first)] = {};
  order.push_back(static_cast<uint16_t>(first));
  bool handshaken = false;
  uint64_t start_us = 0;
  uint32_t retransmissions_before = 0;

  uint64_t now = 0;
  const uint64_t limit_us = 3'600'000'000ull;
  for (; now < limit_us && done < commands + 1; now += 50) {
    if (handshaken) {
      while (queued < commands && sender.can_queue()) {
        SetGains g;
        g.axis = static_cast<uint8_t>(rng() % kAxes);
        g.position_kp = static_cast<int32_t>(rng() >> 33);
        g.velocity_kp = static_cast<int32_t>(queued);
        uint8_t payload[kMaxPayloadSize];
        const size_t n = encode_payload(g, payload);
        const int32_t seq = sender.queue(SetGains::kId, payload, n);
        sent[static_cast<uint16_t>(seq)] = std::vector<uint8_t>(payload, payload + n);
        order.push_back(static_cast<uint16_t>(seq));
        ++queued;
      }
    }
    sender.service(now, [&](const CommandSender<8>::Slot& s) {
      uint8_t wire[kMaxWireSize];
      const size_t w = encode_frame({kProtocolVersion, s.message_id, s.sequence, s.flags, 0}, s.payload, s.size, wire,
                                    sizeof wire);
      to_fw.send(now, std::vector<uint8_t>(wire, wire + w));
    }, on_done);
    if (now % 1000 == 0) {  // a setpoint stream at 1 kHz alongside
      AxisTargets t;
      t.angle[0] = static_cast<int32_t>(now);
      to_fw.send(now, frame_of(t, setpoint_sequence++));
    }
    to_fw.deliver(now, [&](uint8_t b) { fw.on_byte(b, to_host, now); });
    to_host.deliver(now, [&](uint8_t b) {
      if (!host_rx.push(b)) return;
      if (host_rx.header().message_id == Nak::kId) {
        Nak nak;
        ASSERT_EQ(decode_payload(host_rx.payload(), host_rx.payload_size(), nak), DecodeError::none);
        ASSERT_EQ(nak.reason, static_cast<uint8_t>(NakReason::resend));
        sender.on_resend_request(nak.sequence, now);
        return;
      }
      if (host_rx.header().message_id != Ack::kId) return;
      Ack ack;
      ASSERT_EQ(decode_payload(host_rx.payload(), host_rx.payload_size(), ack), DecodeError::none);
      ASSERT_TRUE(sent.count(ack.sequence)) << "an ack for a command never sent: a corrupted frame got through";
      sender.on_reply(ack.sequence, false, 0, now, on_done);
    });
    if (!handshaken && done >= 1) {
      handshaken = true;
      start_us = now;  // throughput from here: the garbage before it held the line ~0.7 s
      retransmissions_before = sender.retransmissions();
    }
  }
  EXPECT_EQ(done, commands + 1) << "not every command completed in " << now / 1000 << " ms; receiver expects "
                                << fw.commands.expected() << ", executed " << fw.executed.size() << ", last executed "
                                << (fw.executed.empty() ? -1 : fw.executed.back().sequence) << ", queued " << queued;

  for (size_t i = 0; i < sender.window(); ++i) {
    const auto& slot = sender.slots()[i];
    if (slot.used) {
      ADD_FAILURE() << "still in flight: sequence " << slot.sequence << " tries " << slot.tries << " cached reply "
                    << (fw.commands.cached(slot.sequence) != nullptr);
    }
  }
  // Exactly once, in order, unaltered.
  EXPECT_EQ(fw.executed.size(), order.size());
  for (size_t i = 0; i < std::min(fw.executed.size(), order.size()); ++i) {
    EXPECT_EQ(fw.executed[i].sequence, order[i]) << i;
    EXPECT_EQ(fw.executed[i].payload, sent[order[i]]) << "command " << i << " executed with other bytes";
  }
  EXPECT_GT(fw.setpoints_applied, 0u);
  const FrameCounters& c = fw.rx.counters();
  return {commands / (static_cast<double>(now - start_us) / 1e6), sender.retransmissions() - retransmissions_before,
          c.bad_crc + c.bad_stuffing + c.too_long + c.too_short + c.bad_version, (now - start_us) / 1000};
}

TEST(ProtocolLink, CleanLinkExecutesEveryCommandOnce) {
  const Result r = run_link(Faults{}, 2000, 1);
  EXPECT_EQ(r.retransmissions, 0u);
  std::printf("clean link: %.0f commands/s\n", r.commands_per_s);
}

TEST(ProtocolLink, DropsDuplicatesReorderingTruncationAndGarbage) {
  Faults f;
  f.drop = 0.05;
  f.duplicate = 0.05;
  f.truncate = 0.03;
  f.garbage = 0.02;
  f.max_jitter_us = 3000;
  const Result r = run_link(f, 2000, 2);
  EXPECT_GT(r.retransmissions, 0u);
  EXPECT_GT(r.rejected_frames, 0u);
  std::printf("drop/dup/reorder/truncate/garbage: %.0f commands/s, %u retransmissions\n", r.commands_per_s,
              r.retransmissions);
}

TEST(ProtocolLink, ExactlyOnceAtEveryBitErrorRateWithThroughput) {
  for (double ber : {1e-5, 1e-4, 1e-3, 1e-2}) {
    Faults f;
    f.bit_error_rate = ber;
    f.duplicate = 0.01;
    f.max_jitter_us = 500;
    const int commands = ber >= 1e-2 ? 100 : 1000;
    const Result r = run_link(f, commands, static_cast<uint64_t>(1 / ber));
    std::printf("BER %.0e: %.2f commands/s, %u retransmissions, %u frames rejected, %llu ms\n", ber,
                r.commands_per_s, r.retransmissions, r.rejected_frames, static_cast<unsigned long long>(r.sim_ms));
    if (ber >= 1e-3) {
      EXPECT_GT(r.rejected_frames, 0u);
    }
  }
}

}  // namespace
}  // namespace headkit::protocol
