// SPDX-License-Identifier: MIT
// device_text: what the head sends as text comes out as valid UTF-8 whatever its bytes,
// keeping every well-formed character and escaping every other byte as \xNN.
#include <gtest/gtest.h>

#include <random>
#include <string>

#include "headkit/device/device_text.hpp"
#include "headkit/protocol/wire.hpp"

namespace headkit::device {
namespace {

// Strict UTF-8 validity (RFC 3629), written independently of the code under test.
bool valid_utf8(const std::string& s) {
  for (std::size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    std::size_t n = c < 0x80 ? 1 : (c >> 5) == 6 ? 2 : (c >> 4) == 14 ? 3 : (c >> 3) == 30 ? 4 : 0;
    if (n == 0 || i + n > s.size()) return false;
    uint32_t cp = n == 1 ? c : n == 2 ? c & 0x1F : n == 3 ? c & 0x0F : c & 0x07;
    for (std::size_t k = 1; k < n; ++k) {
      const auto b = static_cast<unsigned char>(s[i + k]);
      if ((b & 0xC0) != 0x80) return false;
      cp = (cp << 6) | (b & 0x3F);
    }
    const uint32_t least[5] = {0, 0, 0x80, 0x800, 0x10000};
    if (cp < least[n] || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return false;
    i += n;
  }
  return true;
}

TEST(DeviceText, KeepsWellFormedTextAndEscapesEveryOtherByte) {
  EXPECT_EQ(device_text("headkit-fw", 24), "headkit-fw");
  EXPECT_EQ(device_text("caf\xc3\xa9 \xe2\x82\xac", 24), "caf\xc3\xa9 \xe2\x82\xac");
  EXPECT_EQ(device_text("ab\xe2\x82", 16), "ab\\xE2\\x82");  // a character cut at the field's end
  EXPECT_EQ(device_text("\xff\xfe", 16), "\\xFF\\xFE");
  EXPECT_EQ(device_text("\xc0\xaf", 16), "\\xC0\\xAF");           // overlong
  EXPECT_EQ(device_text("\xed\xa0\x80", 16), "\\xED\\xA0\\x80");  // a surrogate
  EXPECT_EQ(device_text("a\tb", 16), "a\\x09b");                  // control characters too
  EXPECT_EQ(device_text("abcdefgh", 4), "abcd");                  // no NUL within the field
}

TEST(DeviceText, AnyBytesComeOutValid) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 20000; ++trial) {
    char field[17] = {};
    for (int i = 0; i < 16; ++i) field[i] = static_cast<char>(rng() % 2 ? 0x80 + rng() % 128 : rng() % 256);
    const std::string out = device_text(field, 16);
    ASSERT_TRUE(valid_utf8(out)) << trial;
  }
}

TEST(DeviceText, TheFirmwaresTextFieldNeverCutsACharacter) {
  protocol::Text<16> t;
  t.set("abcdefghijklmn\xe2\x82\xac");  // 17 bytes: the euro sign does not fit
  EXPECT_EQ(std::string(t.chars), "abcdefghijklmn");
  t.set("abcdefghijklm\xe2\x82\xac");  // 16 bytes: it does
  EXPECT_EQ(std::string(t.chars), "abcdefghijklm\xe2\x82\xac");
  t.set("abcdefghijklmno\xc3\xa9");
  EXPECT_EQ(std::string(t.chars), "abcdefghijklmno");
  std::mt19937 rng(4);
  const char* pieces[] = {"a", "\xc3\xa9", "\xe2\x82\xac", "\xf0\x9f\x99\x82"};
  for (int trial = 0; trial < 5000; ++trial) {
    std::string s;
    while (s.size() < 24) s += pieces[rng() % 4];
    t.set(s.c_str());
    ASSERT_TRUE(valid_utf8(t.chars)) << trial;
    ASSERT_EQ(s.compare(0, std::string(t.chars).size(), t.chars), 0);
    ASSERT_GE(std::string(t.chars).size(), 13u);
  }
}

}  // namespace
}  // namespace headkit::device
