// SPDX-License-Identifier: MIT
// Writes the golden byte traces of a scripted session, one file per direction, from the
// codec as it is now. tests/golden/check_traces.sh compares them with the committed ones,
// so any change to the wire format shows up as a diff to review.
//   headkit_make_trace HOST_TO_DEVICE.bin DEVICE_TO_HOST.bin
#include <cstdio>
#include <vector>

#include "headkit/protocol/frame.hpp"
#include "headkit/protocol/messages.hpp"
#include "headkit/protocol/reliability.hpp"

using namespace headkit::protocol;

namespace {
struct Stream {
  std::vector<uint8_t> bytes;
  template <class M>
  void add(const M& m, uint16_t seq, uint32_t time_us, uint8_t flags = 0) {
    uint8_t p[kMaxPayloadSize], w[kMaxWireSize];
    const size_t n = encode_frame({kProtocolVersion, M::kId, seq, flags, time_us}, p, encode_payload(m, p), w,
                                  sizeof w);
    bytes.insert(bytes.end(), w, w + n);
  }
  bool write(const char* path) const {
    FILE* f = std::fopen(path, "wb");
    if (f == nullptr) return false;
    std::fwrite(bytes.data(), 1, bytes.size(), f);
    return std::fclose(f) == 0;
  }
};
}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: headkit_make_trace HOST_TO_DEVICE.bin DEVICE_TO_HOST.bin\n");
    return 2;
  }
  Stream host, device;
  IdentifyRequest hello;
  hello.host_schema_hash = kSchemaHash;
  host.add(hello, 1000, 100, kFlagSync);
  Identify id;
  id.protocol_version = kProtocolVersion;
  id.firmware_build.set("trace-1");
  id.board.set("qemu-an386");
  id.schema_hash = kSchemaHash;
  id.axis_count = 3;
  id.axis_name_0.set("alt");
  id.axis_name_1.set("az_left");
  id.axis_name_2.set("az_right");
  for (int a = 0; a < kAxes; ++a) {
    id.joint_min[a] = -(1 << 29);
    id.joint_max[a] = 1 << 29;
    id.counts_per_rev[a] = 135168;
  }
  id.loop_rate_hz = 10000;
  id.receive_window = kReceiveWindow;
  device.add(id, 0, 5000);
  Ack ack;
  ack.sequence = 1000;
  ack.message_id = IdentifyRequest::kId;
  device.add(ack, 1, 5010);
  SetGains g;
  g.axis = 0, g.position_kp = 40 << 16, g.velocity_kp = 3 << 16, g.velocity_ki = 1 << 14;
  g.acceleration_ff = 1 << 16, g.integrator_limit = 500 << 16;
  host.add(g, 1001, 900);
  ack.sequence = 1001;
  ack.message_id = SetGains::kId;
  device.add(ack, 2, 5600);
  Enable e;
  e.axis_mask = kAllAxesMask;
  host.add(e, 1002, 1200);
  ack.sequence = 1002;
  ack.message_id = Enable::kId;
  device.add(ack, 3, 5900);
  SetLimits l;
  l.axis = 2, l.min_angle = -(1 << 29), l.max_angle = (1 << 30) + 1, l.max_velocity = 9000, l.max_acceleration = 900;
  host.add(l, 1003, 1500);
  Nak nak;
  nak.sequence = 1003;
  nak.message_id = SetLimits::kId;
  nak.reason = static_cast<uint8_t>(NakReason::beyond_limits);
  nak.detail = 2;
  device.add(nak, 4, 6200);
  for (uint16_t i = 0; i < 3; ++i) {
    AxisTargets t;
    t.angle[0] = 1000000 * (i + 1), t.angle[1] = -2000000, t.angle[2] = 3000000;
    t.velocity[0] = 5000;
    t.flags = AxisTargets::kHasVelocity;
    host.add(t, i, 2000 + 1000u * i);
  }
  TelemetryRequest tr;
  tr.rate_hz = 1000;
  host.add(tr, 1004, 5000);
  ack.sequence = 1004;
  ack.message_id = TelemetryRequest::kId;
  device.add(ack, 5, 9600);
  for (uint16_t i = 0; i < 3; ++i) {
    Telemetry t;
    for (int a = 0; a < kAxes; ++a) {
      t.position[a] = 999000 * (i + 1) + a;
      t.following_error[a] = static_cast<int16_t>(-12 * (a + 1));
      t.velocity[a] = static_cast<int16_t>(140 * i);
      t.effort[a] = static_cast<int8_t>(10 * a - 5);
      t.state[a] = 2;
    }
    device.add(t, i, 10000 + 1000u * i);
  }
  DebugText d;
  d.text.set("trace done");
  device.add(d, 0, 13000);
  return host.write(argv[1]) && device.write(argv[2]) ? 0 : 1;
}
