// headkit-framedump: decodes a byte stream of the headkit protocol (a capture of either
// direction of the link) and prints each frame with its message's fields, and what was
// rejected.   headkit-framedump [FILE]   (standard input without FILE)
#include <cstdio>
#include <cstring>
#include <string>

#include "headkit/protocol/frame.hpp"
#include "headkit/protocol/messages.hpp"

namespace {

using namespace headkit::protocol;

struct Printer {
  std::string out;
  template <class T>
  void field(const char* name, const T& v) {
    out += std::string(" ") + name + "=" + std::to_string(static_cast<long long>(v));
  }
  template <class T, size_t N>
  void field(const char* name, const T (&v)[N]) {
    out += std::string(" ") + name + "=[";
    for (size_t i = 0; i < N; ++i) out += (i ? "," : "") + std::to_string(static_cast<long long>(v[i]));
    out += "]";
  }
  template <size_t N>
  void field(const char* name, const Text<N>& t) {
    out += std::string(" ") + name + "=\"" + t.chars + "\"";
  }
};

}  // namespace

int main(int argc, char** argv) {
  if (argc > 2 || (argc == 2 && std::strcmp(argv[1], "--help") == 0)) {
    std::fprintf(stderr, "usage: headkit-framedump [FILE]\n");
    return argc > 2 ? 2 : 0;
  }
  FILE* in = argc == 2 ? std::fopen(argv[1], "rb") : stdin;
  if (in == nullptr) {
    std::fprintf(stderr, "headkit-framedump: cannot open %s\n", argv[1]);
    return 1;
  }
  FrameDecoder decoder;
  int c;
  while ((c = std::fgetc(in)) != EOF) {
    if (!decoder.push(static_cast<uint8_t>(c))) continue;
    const FrameHeader& h = decoder.header();
    std::string line;
    const bool known = dispatch_id(h.message_id, [&](auto tag) {
      using M = typename decltype(tag)::Message;
      M m;
      const DecodeError e = decode_payload(decoder.payload(), decoder.payload_size(), m);
      Printer p;
      M::fields(m, p);
      line = std::string(M::kName) + (e == DecodeError::none ? "" : e == DecodeError::wrong_length ? " (WRONG LENGTH)" : " (OUT OF RANGE)") + p.out;
    });
    if (!known) line = "unknown id " + std::to_string(h.message_id) + ", " + std::to_string(decoder.payload_size()) + " bytes";
    std::printf("seq %5u  t %8u us  flags %x  %s\n", h.sequence, h.time_us, h.flags, line.c_str());
  }
  const FrameCounters& k = decoder.counters();
  std::printf("frames %u  rejected: crc %u, stuffing %u, too long %u, too short %u, version %u; bytes dropped %u\n",
              k.frames, k.bad_crc, k.bad_stuffing, k.too_long, k.too_short, k.bad_version, k.bytes_dropped);
  if (in != stdin) std::fclose(in);
  return 0;
}
