// SPDX-License-Identifier: MIT
#include "semihosted_flash.hpp"

#include <string.h>

namespace headkit::board {
namespace {

namespace sh = semihosting;

constexpr uint8_t kErasedByte = 0xFF;
constexpr uint32_t kErasedWord = 0xFFFFFFFFu;
constexpr int32_t kHostEnoent = 2;  // the host's (Linux's) "no such file"
constexpr char kOption[] = "--flash ";
constexpr size_t kCommandLineCapacity = 512;  // the option and a path

constexpr uint32_t kDecimalBase = 10;
// Room for any int32_t in decimal and its NUL; for "host errno " and one.
constexpr size_t kDecimalChars = 12, kReasonChars = 32;
constexpr size_t kSizeTextChars = 128;  // the wrong size's sentence
using DecimalText = char[kDecimalChars];
using ReasonText = char[kReasonChars];

// What the console says, in pieces (no printf in this image).
void say(const char* a, const char* b = "", const char* c = "") {
  sh::write_console(a);
  sh::write_console(b);
  sh::write_console(c);
}

// `v` in decimal, into `out`.
const char* decimal(int32_t v, DecimalText& out) {
  char* p = out + sizeof out;
  *--p = 0;
  uint32_t u = v < 0 ? 0u - static_cast<uint32_t>(v) : static_cast<uint32_t>(v);
  do {
    *--p = static_cast<char>('0' + u % kDecimalBase);
    u /= kDecimalBase;
  } while (u != 0);
  if (v < 0) *--p = '-';
  return p;
}

// The host's errno as a reason a person can act on (Linux's numbers; the rest by number).
struct HostError {
  int32_t number;
  const char* text;
};
constexpr HostError kHostErrors[] = {
    {kHostEnoent, "no such file or directory"},
    {13, "permission denied"},
    {20, "a part of the path is not a folder"},
    {21, "is a directory"},
    {28, "no space left on device"},
    {30, "read-only file system"},
};
const char* reason(int32_t host_errno, ReasonText& out) {
  for (const HostError& e : kHostErrors) {
    if (e.number == host_errno) return e.text;
  }
  DecimalText number;
  strcpy(out, "host errno ");
  strcat(out, decimal(host_errno, number));
  return out;
}

}  // namespace

bool SemihostedFlash::open_from_command_line() {
  static char line[kCommandLineCapacity];
  if (!sh::command_line(line, sizeof line)) {
    say("qemu-head: the semihosting command line does not fit in the image's buffer (a path that long?)",
        ", so the head has no flash\n");
    return false;
  }
  if (strncmp(line, kOption, sizeof kOption - 1) != 0 || line[sizeof kOption - 1] == 0) {
    say("qemu-head: the semihosting command line is '", line, "', not '--flash PATH', so the head has no flash\n");
    return false;
  }
  return open(line + sizeof kOption - 1);
}

bool SemihostedFlash::open(const char* path) {
  ReasonText why;
  bool created = false;
  file_ = sh::open(path, sh::OpenMode::read_write_binary);  // never truncates
  if (file_ == sh::kNoFile) {
    const int32_t host_errno = sh::host_errno();
    if (host_errno != kHostEnoent) return give_up(path, reason(host_errno, why));
    // Absent: a new flash, erased.
    file_ = sh::open(path, sh::OpenMode::create_read_write_binary);
    if (file_ == sh::kNoFile) return give_up(path, reason(sh::host_errno(), why));
    created = true;
    if (!fill_erased()) return give_up(path, "could not be written erased");
  }
  const int32_t length = sh::length(file_);
  if (length != static_cast<int32_t>(kFileBytes)) {
    // Not this flash (or another board's): read nothing, write nothing.
    DecimalText number;
    static char text[kSizeTextChars];
    strcpy(text, decimal(length, number));
    strcat(text, " bytes, not the ");
    strcat(text, decimal(static_cast<int32_t>(kFileBytes), number));
    strcat(text, " of two ");
    strcat(text, decimal(static_cast<int32_t>(kSectorBytes), number));
    strcat(text, "-byte sectors (not a headkit flash file?)");
    return give_up(path, text);
  }
  if (!sh::seek(file_, 0) || !sh::read(file_, image_, sizeof image_)) return give_up(path, "could not be read");
  say("qemu-head: configuration flash in ", path, created ? " (created erased)\n" : "\n");
  return true;
}

bool SemihostedFlash::give_up(const char* path, const char* what) {
  if (is_open()) sh::close(file_);
  file_ = sh::kNoFile;
  say("qemu-head: --flash ", path, ": ");
  say(what, ", so the head has no flash\n");
  return false;
}

bool SemihostedFlash::fill_erased() {
  memset(image_, kErasedByte, sizeof image_);
  return write_through(0, kFileBytes);
}

bool SemihostedFlash::write_through(uint32_t at, uint32_t size) {
  return is_open() && sh::seek(file_, at) && sh::write(file_, image_ + at, size);
}

void SemihostedFlash::read(int sector, uint32_t offset, uint8_t* out, size_t size) {
  for (size_t i = 0; i < size; ++i) {
    const uint64_t at = uint64_t{offset} + i;
    const bool inside = sector >= 0 && sector < kSectorCount && at < kSectorBytes;
    out[i] = inside ? image_[static_cast<uint32_t>(sector) * kSectorBytes + at] : kErasedByte;
  }
}

bool SemihostedFlash::erase(int sector) {
  if (sector < 0 || sector >= kSectorCount) return false;
  const uint32_t base = static_cast<uint32_t>(sector) * kSectorBytes;
  memset(image_ + base, kErasedByte, kSectorBytes);
  return write_through(base, kSectorBytes);
}

bool SemihostedFlash::program_word(int sector, uint32_t offset, uint32_t word) {
  if (sector < 0 || sector >= kSectorCount || offset % kWordBytes != 0 || offset > kSectorBytes - kWordBytes) {
    return false;
  }
  const uint32_t at = static_cast<uint32_t>(sector) * kSectorBytes + offset;
  uint32_t was;
  memcpy(&was, image_ + at, sizeof was);  // little-endian, as the file
  if (was != kErasedWord) return false;   // programmed once between erases
  const uint32_t now = was & word;        // programming only clears bits
  memcpy(image_ + at, &now, sizeof now);
  return write_through(at, kWordBytes);
}

}  // namespace headkit::board
