// SPDX-License-Identifier: MIT
// Little-endian field codecs (floats as their IEEE 754 bits) over a bounded buffer, and the visitors that give every
// message its encoder, decoder, size and schema hash from one field list. Freestanding.
#pragma once

#include <stddef.h>
#include <stdint.h>

namespace headkit::protocol {

// A fixed-size text field (NUL-padded on the wire, always terminated in memory).
template <size_t N>
struct Text {
  char chars[N + 1] = {};
  // Copies s, cut to N bytes; a UTF-8 character that would be cut is left out whole.
  constexpr void set(const char* s) {
    size_t i = 0;
    for (; s[i] != 0 && i < N; ++i) chars[i] = s[i];
    if (s[i] != 0 && (static_cast<unsigned char>(s[i]) & 0xC0) == 0x80) {
      // The cut falls inside a character: back to its lead byte (at most 3 back).
      size_t lead = i;
      while (lead > 0 && i - lead < 3 && (static_cast<unsigned char>(chars[lead - 1]) & 0xC0) == 0x80) --lead;
      i = lead > 0 ? lead - 1 : 0;
    }
    for (; i <= N; ++i) chars[i] = 0;
  }
  constexpr bool operator==(const Text& o) const {
    for (size_t i = 0; i < N; ++i) {
      if (chars[i] != o.chars[i]) return false;
    }
    return true;
  }
};

namespace wire {

// Type codes folded into the schema hash, so a changed field type changes the hash.
template <class T>
struct TypeCode;
template <>
struct TypeCode<uint8_t> {
  static constexpr uint32_t value = 1;
};
template <>
struct TypeCode<int8_t> {
  static constexpr uint32_t value = 2;
};
template <>
struct TypeCode<uint16_t> {
  static constexpr uint32_t value = 3;
};
template <>
struct TypeCode<int16_t> {
  static constexpr uint32_t value = 4;
};
template <>
struct TypeCode<uint32_t> {
  static constexpr uint32_t value = 5;
};
template <>
struct TypeCode<int32_t> {
  static constexpr uint32_t value = 6;
};
template <>
struct TypeCode<float> {
  static constexpr uint32_t value = 7;
};  // IEEE 754 binary32

template <class T>
constexpr size_t size_of() {
  return sizeof(T);
}

// Counts the encoded size.
struct Sizer {
  size_t size = 0;
  template <class T>
  constexpr void field(const char*, const T&) {
    size += sizeof(T);
  }
  template <class T, size_t N>
  constexpr void field(const char*, const T (&)[N]) {
    size += sizeof(T) * N;
  }
  template <size_t N>
  constexpr void field(const char*, const Text<N>&) {
    size += N;
  }
};

// FNV-1a over field names, type codes and lengths: the schema's fingerprint.
struct Hasher {
  uint32_t hash = 2166136261u;
  constexpr void byte(uint8_t b) {
    hash ^= b;
    hash *= 16777619u;
  }
  constexpr void word(uint32_t w) {
    for (int i = 0; i < 4; ++i) byte(static_cast<uint8_t>(w >> (8 * i)));
  }
  constexpr void name(const char* s) {
    while (*s) byte(static_cast<uint8_t>(*s++));
    byte(0);
  }
  template <class T>
  constexpr void field(const char* n, const T&) {
    name(n);
    word(TypeCode<T>::value);
  }
  template <class T, size_t N>
  constexpr void field(const char* n, const T (&)[N]) {
    name(n);
    word(TypeCode<T>::value);
    word(static_cast<uint32_t>(N));
  }
  template <size_t N>
  constexpr void field(const char* n, const Text<N>&) {
    name(n);
    word(100);
    word(static_cast<uint32_t>(N));
  }
};

struct Writer {
  uint8_t* out;
  size_t at = 0;
  void put(float v) { put(__builtin_bit_cast(uint32_t, v)); }
  template <class T>
  void put(T v) {
    using U = typename Unsigned<T>::type;
    const U u = static_cast<U>(v);
    for (size_t i = 0; i < sizeof(T); ++i) out[at++] = static_cast<uint8_t>(u >> (8 * i));
  }
  template <class T>
  void field(const char*, const T& v) {
    put(v);
  }
  template <class T, size_t N>
  void field(const char*, const T (&v)[N]) {
    for (size_t i = 0; i < N; ++i) put(v[i]);
  }
  template <size_t N>
  void field(const char*, const Text<N>& t) {
    for (size_t i = 0; i < N; ++i) out[at++] = static_cast<uint8_t>(t.chars[i]);
  }

  template <class T>
  struct Unsigned {
    using type = T;
  };
};
template <>
struct Writer::Unsigned<int8_t> {
  using type = uint8_t;
};
template <>
struct Writer::Unsigned<int16_t> {
  using type = uint16_t;
};
template <>
struct Writer::Unsigned<int32_t> {
  using type = uint32_t;
};

struct Reader {
  const uint8_t* in;
  size_t at = 0;
  template <class T>
  T get() {
    typename Writer::Unsigned<T>::type u = 0;
    for (size_t i = 0; i < sizeof(T); ++i) u = static_cast<decltype(u)>(u | (decltype(u)(in[at++]) << (8 * i)));
    return static_cast<T>(u);
  }
  template <class T>
  void field(const char*, T& v) {
    v = get<T>();
  }
  void field(const char*, float& v) { v = __builtin_bit_cast(float, get<uint32_t>()); }
  template <class T, size_t N>
  void field(const char*, T (&v)[N]) {
    for (size_t i = 0; i < N; ++i) field("", v[i]);
  }
  template <size_t N>
  void field(const char*, Text<N>& t) {
    for (size_t i = 0; i < N; ++i) t.chars[i] = static_cast<char>(in[at++]);
    t.chars[N] = 0;
  }
};

}  // namespace wire
}  // namespace headkit::protocol
