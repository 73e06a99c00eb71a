// SPDX-License-Identifier: MIT
// The enums that travel on the wire (axis state, fault codes, Nak reasons) each have one
// table of (value, name): both ends print names from it, and the schema hash folds it in
// (messages.hpp), so renumbering or renaming a value changes the hash and a host built
// against the old table cannot enable the motors. Freestanding, constexpr.
#pragma once

#include <stddef.h>
#include <stdint.h>

#include "headkit/protocol/wire.hpp"

namespace headkit::protocol {

struct EnumName {
  uint8_t value;
  const char* name;
};

// For a list macro X(name, value) ...: the enumerators, and the table's entries.
#define HEADKIT_ENUM_VALUE(NAME, VALUE) NAME = (VALUE),
#define HEADKIT_ENUM_NAME(NAME, VALUE) EnumName{(VALUE), #NAME},

// The name of `value` in `table`, or "unknown".
template <size_t N>
constexpr const char* name_in(const EnumName (&table)[N], uint8_t value) {
  for (const EnumName& e : table) {
    if (e.value == value) return e.name;
  }
  return "unknown";
}

// Whether a table lists first, first + 1, ... in order (no gap, no repeat): what the
// wire's range checks assume.
template <size_t N>
constexpr bool dense_from(const EnumName (&table)[N], uint8_t first) {
  for (size_t i = 0; i < N; ++i) {
    if (table[i].value != first + i) return false;
  }
  return true;
}

template <size_t N>
constexpr void fold_table(wire::Hasher& h, const char* enum_name, const EnumName (&table)[N]) {
  h.name(enum_name);
  for (const EnumName& e : table) {
    h.byte(e.value);
    h.name(e.name);
  }
}

}  // namespace headkit::protocol
