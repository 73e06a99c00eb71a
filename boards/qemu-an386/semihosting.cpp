// SPDX-License-Identifier: MIT
#include "semihosting.hpp"

#include <string.h>

namespace headkit::board::semihosting {
namespace {

// The operations (ARM's semihosting specification, "Semihosting operations").
constexpr uint32_t kSysOpen = 0x01, kSysClose = 0x02, kSysWrite0 = 0x04, kSysWrite = 0x05, kSysRead = 0x06,
                   kSysSeek = 0x0A, kSysFlen = 0x0C, kSysErrno = 0x13, kSysGetCmdline = 0x15;

uint32_t word_of(const void* p) { return static_cast<uint32_t>(reinterpret_cast<uintptr_t>(p)); }
uint32_t word_of(Handle file) { return static_cast<uint32_t>(file); }

}  // namespace

uint32_t call(uint32_t op, const void* argument) {
  register uint32_t r0 __asm__("r0") = op;
  register const void* r1 __asm__("r1") = argument;
  // "memory": the host reads and writes the parameter block and the buffers it names.
  __asm__ volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

Handle open(const char* path, OpenMode mode) {
  const uint32_t block[3] = {word_of(path), static_cast<uint32_t>(mode), static_cast<uint32_t>(strlen(path))};
  return static_cast<Handle>(call(kSysOpen, block));
}

void close(Handle file) {
  const uint32_t block[1] = {word_of(file)};
  call(kSysClose, block);
}

// SYS_READ and SYS_WRITE answer with the number of bytes *not* transferred.
bool read(Handle file, uint8_t* out, size_t size) {
  const uint32_t block[3] = {word_of(file), word_of(out), static_cast<uint32_t>(size)};
  return call(kSysRead, block) == 0;
}

bool write(Handle file, const uint8_t* bytes, size_t size) {
  const uint32_t block[3] = {word_of(file), word_of(bytes), static_cast<uint32_t>(size)};
  return call(kSysWrite, block) == 0;
}

bool seek(Handle file, uint32_t offset) {
  const uint32_t block[2] = {word_of(file), offset};
  return call(kSysSeek, block) == 0;
}

int32_t length(Handle file) {
  const uint32_t block[1] = {word_of(file)};
  return static_cast<int32_t>(call(kSysFlen, block));
}

int32_t host_errno() { return static_cast<int32_t>(call(kSysErrno, nullptr)); }

bool command_line(char* out, size_t capacity) {
  // The host writes the line's length back into the block's second word.
  const uint32_t block[2] = {word_of(out), static_cast<uint32_t>(capacity)};
  return call(kSysGetCmdline, block) == 0;
}

void write_console(const char* text) { call(kSysWrite0, text); }

}  // namespace headkit::board::semihosting
