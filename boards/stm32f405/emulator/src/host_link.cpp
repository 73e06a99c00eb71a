// SPDX-License-Identifier: MIT
#include "stm32emu/host_link.hpp"

namespace headkit::stm32emu {

using namespace protocol;

void HostLink::poll() {
  for (uint8_t b : machine_.wiring().host_take_received()) {
    if (!decoder_.push(b)) continue;
    const uint8_t id = decoder_.header().message_id;
    const uint8_t* p = decoder_.payload();
    const size_t n = decoder_.payload_size();
    if (id == Ack::kId) {
      Ack a;
      if (decode_payload(p, n, a) == DecodeError::none) acks.push_back(a);
    } else if (id == Nak::kId) {
      Nak k;
      if (decode_payload(p, n, k) == DecodeError::none) naks.push_back(k);
    } else if (id == Identify::kId) {
      Identify i;
      if (decode_payload(p, n, i) == DecodeError::none) identify = i;
    } else if (id == Telemetry::kId) {
      Telemetry t;
      if (decode_payload(p, n, t) == DecodeError::none) telemetry.push_back(t);
    } else if (id == FaultReport::kId) {
      FaultReport f;
      if (decode_payload(p, n, f) == DecodeError::none) faults.push_back(f);
    } else if (id == PulseReport::kId) {
      PulseReport r;
      if (decode_payload(p, n, r) == DecodeError::none) pulses.push_back(r);
    } else if (id == HomeReport::kId) {
      HomeReport r;
      if (decode_payload(p, n, r) == DecodeError::none) homings.push_back(r);
    } else if (id == Stats::kId) {
      Stats s;
      if (decode_payload(p, n, s) == DecodeError::none) {
        stats = s;
        stats_time_us = decoder_.header().time_us;
      }
    }
  }
}

std::optional<NakReason> HostLink::nak_reason(uint16_t sequence) const {
  for (const Nak& k : naks) {
    if (k.sequence == sequence && k.reason != static_cast<uint8_t>(NakReason::resend)) {
      return static_cast<NakReason>(k.reason);
    }
  }
  return std::nullopt;
}

bool HostLink::await_answer(uint16_t sequence, uint8_t message_id, double timeout_s) {
  bool acked = false, answered = false;
  const auto done = [&] {
    poll();
    for (const Ack& a : acks) {
      if (a.sequence == sequence && a.message_id == message_id) acked = answered = true;
    }
    for (const Nak& k : naks) {
      if (k.sequence == sequence && k.message_id == message_id && k.reason != static_cast<uint8_t>(NakReason::resend))
        answered = true;
    }
    return answered;
  };
  machine_.run_until(done, timeout_s);
  return acked;
}

bool HostLink::handshake(uint32_t nonce, double timeout_s) {
  IdentifyRequest r;
  r.host_schema_hash = kSchemaHash;
  r.session_nonce = nonce;
  identify.reset();
  const uint16_t seq = send_command(r, kFlagSync);
  const bool acked = await_answer(seq, IdentifyRequest::kId, timeout_s);
  return acked && identify.has_value();
}

std::optional<Stats> HostLink::request_stats(double timeout_s) {
  stats.reset();
  const uint16_t seq = send_command(StatsRequest{});
  machine_.run_until(
      [&] {
        poll();
        return stats.has_value();
      },
      timeout_s);
  (void)seq;
  return stats;
}

}  // namespace headkit::stm32emu
