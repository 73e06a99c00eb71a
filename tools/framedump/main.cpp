// SPDX-License-Identifier: MIT
// headkit-framedump: decodes a byte stream of the headkit protocol (a capture of either
// direction of the link) and prints each frame with its message's fields, and what was
// rejected.   headkit-framedump [FILE]   (standard input without FILE)
#include <cstdio>
#include <cstring>

#include "headkit/device/frame_dump.hpp"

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
  headkit::device::FrameDump dump;
  int c;
  while ((c = std::fgetc(in)) != EOF) {
    if (const auto line = dump.push(static_cast<uint8_t>(c))) std::printf("%s\n", line->c_str());
  }
  std::printf("%s\n", dump.summary().c_str());
  if (in != stdin) std::fclose(in);
  return 0;
}
