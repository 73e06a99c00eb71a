// SPDX-License-Identifier: MIT
#include "headkit/device/frame_dump.hpp"

#include <cstdio>

#include "headkit/device/device_text.hpp"
#include "headkit/protocol/messages.hpp"

namespace headkit::device {
namespace {

using namespace protocol;

// A message's fields as " name=value": integers in decimal, floats to 9 significant
// digits (enough to read back the same float), text escaped as device_text() does.
struct FieldPrinter {
  std::string out;
  static std::string value(float v) {
    char s[32];
    std::snprintf(s, sizeof s, "%.9g", static_cast<double>(v));
    return s;
  }
  template <class T>
  static std::string value(const T& v) {
    return std::to_string(static_cast<long long>(v));
  }
  template <class T>
  void field(const char* name, const T& v) {
    out += std::string(" ") + name + "=" + value(v);
  }
  template <class T, size_t N>
  void field(const char* name, const T (&v)[N]) {
    out += std::string(" ") + name + "=[";
    for (size_t i = 0; i < N; ++i) out += (i ? "," : "") + value(v[i]);
    out += "]";
  }
  template <size_t N>
  void field(const char* name, const Text<N>& t) {
    out += std::string(" ") + name + "=\"" + device_text(t) + "\"";
  }
};

}  // namespace

std::optional<std::string> FrameDump::push(uint8_t byte) {
  if (!decoder_.push(byte)) return std::nullopt;
  const FrameHeader& h = decoder_.header();
  std::string body;
  const bool known = dispatch_id(h.message_id, [&](auto tag) {
    using M = typename decltype(tag)::Message;
    M m;
    const DecodeError e = decode_payload(decoder_.payload(), decoder_.payload_size(), m);
    FieldPrinter p;
    M::fields(m, p);
    const char* verdict = e == DecodeError::none           ? ""
                          : e == DecodeError::wrong_length ? " (WRONG LENGTH)"
                                                           : " (OUT OF RANGE)";
    body = std::string(M::kName) + verdict + p.out;
  });
  if (!known) {
    body = "unknown id " + std::to_string(h.message_id) + ", " + std::to_string(decoder_.payload_size()) + " bytes";
  }
  char head[64];
  std::snprintf(head, sizeof head, "seq %5u  t %8u us  flags %x  ", static_cast<unsigned>(h.sequence),
                static_cast<unsigned>(h.time_us), static_cast<unsigned>(h.flags));
  return head + body;
}

std::string FrameDump::summary() const {
  const FrameCounters& k = decoder_.counters();
  char s[200];
  std::snprintf(s, sizeof s,
                "frames %u  rejected: crc %u, stuffing %u, too long %u, too short %u, version %u; bytes dropped %u",
                k.frames, k.bad_crc, k.bad_stuffing, k.too_long, k.too_short, k.bad_version, k.bytes_dropped);
  return s;
}

}  // namespace headkit::device
