// SPDX-License-Identifier: MIT
// The QEMU head's configuration flash, kept in a host file (tools/qemu-head.sh --flash
// FILE) so that a saved configuration survives a restart, as headkit-sim's --flash does:
// the same file, two 16 KiB sectors one after the other, created erased (0xFF) if absent.
//
// Why semihosting: the file must be written while the image runs, at each erase and each
// word programmed. The board model has no flash device; a RAM or pflash block filled by
// QEMU's `-device loader` (or `-drive if=pflash`, which mps2-an386 does not wire) is read
// at start and never written back, so a save would be lost with the emulator. Semihosting
// file calls (SYS_OPEN, SYS_READ, SYS_WRITE, SYS_SEEK, SYS_FLEN) reach the host's own
// open/read/write, so each change is in the host's file (its page cache) when the call
// returns: a `kill -9` of QEMU right after a save leaves the saved record in the file.
//
// NOR semantics in RAM, as the configuration store expects (firmware/config_flash.hpp): an
// erase sets a sector to 0xFF, programming clears bits of an erased word only (a word not
// erased is refused, unchanged); each change is then written through to the file. Reads
// come from the RAM copy, taken once at open.
//
// Blocking: open(), erase() and program_word() stop the guest for their semihosting calls
// (a host system call each: an erase one seek and one 16 KiB write, a word one seek and
// one 4-byte write). The core calls erase/program only from the command path (ConfigSave,
// ConfigErase, run by on_byte in the main loop between ticks, every axis disabled and at
// rest), and reads at construction, before the first tick: never inside the tick.
// Threads: the main loop only.
#pragma once

#include <stddef.h>
#include <stdint.h>

#include "headkit/firmware/config_flash.hpp"
#include "semihosting.hpp"

namespace headkit::board {

class SemihostedFlash final : public firmware::ConfigFlash {
 public:
  static constexpr uint32_t kSectorBytes = 16 * 1024;  // as headkit-sim's and the STM32F405's sectors
  static constexpr uint32_t kFileBytes = kSectorBytes * kSectorCount;

  // Opens the file named on QEMU's semihosting command line, `--flash PATH` (the rest of
  // the line is the path, spaces and all); see open(). False, said on QEMU's stderr, when
  // the line is not that.
  bool open_from_command_line();
  // Opens `path` on the host (created erased if it does not exist) and reads it in. False,
  // with a line on QEMU's stderr naming the file and what was wrong, when it cannot be
  // opened or created or is not kFileBytes long; such a file is left as it was.
  bool open(const char* path);
  bool is_open() const { return file_ != semihosting::kNoFile; }

  // ConfigFlash
  uint32_t sector_size_bytes() const override { return kSectorBytes; }
  // Bytes outside the sector are not read: `out` gets 0xFF for them (the erased value).
  void read(int sector, uint32_t offset, uint8_t* out, size_t size) override;
  bool erase(int sector) override;
  bool program_word(int sector, uint32_t offset, uint32_t word) override;

 private:
  // Bytes [at, at + size) of the image into the file: false if the host refused.
  bool write_through(uint32_t at, uint32_t size);
  bool fill_erased();
  // Closes the file (if open) and says why on QEMU's stderr: false, for open() to return.
  bool give_up(const char* path, const char* what);

  semihosting::Handle file_ = semihosting::kNoFile;
  uint8_t image_[kFileBytes];  // sector 0 then sector 1, as in the file
};

}  // namespace headkit::board
