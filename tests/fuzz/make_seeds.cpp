// SPDX-License-Identifier: MIT
// Writes the fuzz corpus's seeds: one valid frame of every message, a session opening,
// and a few classic troublemakers. Run once; the files are committed.
//   c++ -std=c++17 -I protocol/include tests/fuzz/make_seeds.cpp protocol/src/*.cpp -o /tmp/seeds && /tmp/seeds
//   tests/fuzz/corpus
#include <cstdio>
#include <string>
#include <vector>

#include "headkit/protocol/frame.hpp"
#include "headkit/protocol/messages.hpp"
#include "headkit/protocol/reliability.hpp"

using namespace headkit::protocol;

static void write(const std::string& path, const std::vector<uint8_t>& bytes) {
  FILE* f = std::fopen(path.c_str(), "wb");
  std::fwrite(bytes.data(), 1, bytes.size(), f);
  std::fclose(f);
}

template <class M>
static std::vector<uint8_t> frame(const M& m, uint16_t seq, uint8_t flags = 0) {
  uint8_t p[kMaxPayloadSize], w[kMaxWireSize];
  const size_t n = encode_payload(m, p);
  const size_t k = encode_frame({kProtocolVersion, M::kId, seq, flags, 0}, p, n, w, sizeof w);
  return std::vector<uint8_t>(w, w + k);
}

template <class... M>
static void all(const std::string& dir, MessageList<M...>) {
  ((write(dir + "/" + M::kName, frame(M{}, 1))), ...);
}

int main(int argc, char** argv) {
  const std::string dir = argc > 1 ? argv[1] : ".";
  all(dir, AllMessages{});
  IdentifyRequest hello;
  hello.host_schema_hash = kSchemaHash;
  std::vector<uint8_t> session = frame(hello, 10, kFlagSync);
  SetGains g;
  g.axis = 1;
  for (uint16_t s = 11; s < 15; ++s) {
    const auto f = frame(g, s);
    session.insert(session.end(), f.begin(), f.end());
  }
  write(dir + "/session_opening", session);
  write(dir + "/zeros", std::vector<uint8_t>(64, 0));
  write(dir + "/no_delimiter", std::vector<uint8_t>(600, 0x41));
  return 0;
}
