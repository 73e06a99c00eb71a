// SPDX-License-Identifier: MIT
// ARM semihosting as QEMU serves it (`-semihosting-config enable=on,target=native`): the
// image asks the emulator, through `bkpt 0xAB`, to act on the host's files and console.
// Only the calls the images use. Each one stops the guest until the host has done it (a
// host system call: tens of microseconds), so none belongs in the control tick.
//
// Only with semihosting enabled: without it QEMU takes `bkpt 0xAB` as a debug event with no
// debugger, which escalates to a HardFault. An image calls these only when told that
// QEMU was started so (tools/qemu-head.sh --flash, the power-up block's flash word).
//
// Threads: the main loop only (never an interrupt handler); every call blocks.
#pragma once

#include <stddef.h>
#include <stdint.h>

namespace headkit::board::semihosting {

// A host file's handle (SYS_OPEN's answer); kNoFile when the open failed.
using Handle = int32_t;
inline constexpr Handle kNoFile = -1;

// SYS_OPEN's modes, as the ARM semihosting specification numbers fopen's.
enum class OpenMode : uint32_t { read_write_binary = 3, create_read_write_binary = 7 };

// One call: operation `op` (the specification's SYS_* number) with `argument` in r1 (a
// parameter block's address, or a value); its r0 answer.
uint32_t call(uint32_t op, const void* argument);

// Opens `path` (NUL-terminated) on the host.
Handle open(const char* path, OpenMode mode);
void close(Handle file);
// Reads `size` bytes from the file's current position: true if all of them came.
bool read(Handle file, uint8_t* out, size_t size);
// Writes `size` bytes at the current position (to the host's write(): what is written
// survives the emulator being killed): true if all of them went.
bool write(Handle file, const uint8_t* bytes, size_t size);
// Moves the file's position to `offset` bytes from its start.
bool seek(Handle file, uint32_t offset);
// The file's length in bytes, or -1.
int32_t length(Handle file);
// The host's errno after the last call that failed (the host's numbering: Linux's here).
int32_t host_errno();
// The command line QEMU was given (its `-semihosting-config arg=` words joined by
// spaces) into `out` (NUL-terminated); false if it does not fit in `capacity`.
bool command_line(char* out, size_t capacity);
// Writes a NUL-terminated text to QEMU's debug console (its stderr).
void write_console(const char* text);

}  // namespace headkit::board::semihosting
