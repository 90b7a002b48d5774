// Names read from capture files reach Python as valid UTF-8 whatever their bytes.
#include <gtest/gtest.h>

#include "io/text_encoding.hpp"

using mocaplabel::io::is_valid_utf8;
using mocaplabel::io::utf8_text;

TEST(TextEncoding, ValidUtf8IsKeptAsItIs) {
  EXPECT_EQ(utf8_text("LASI"), "LASI");
  EXPECT_EQ(utf8_text("R.Kn\xC3\xA4"
                      "e"),
            "R.Kn\xC3\xA4"
            "e");  // an umlaut, already UTF-8
  EXPECT_EQ(utf8_text("\xE2\x82\xAC"), "\xE2\x82\xAC");  // the euro sign, three bytes
}

TEST(TextEncoding, OtherBytesAreReadAsLatin1) {
  EXPECT_EQ(utf8_text("Kn\xE4"
                      "e"),
            "Kn\xC3\xA4"
            "e");  // Latin-1 a-umlaut
  EXPECT_EQ(utf8_text("\x9D"), "\xC2\x9D");  // a lone continuation byte
  EXPECT_EQ(utf8_text("ab\xC3"), "ab\xC3\x83");  // a sequence cut off at the end
}

TEST(TextEncoding, RejectsOverlongSurrogateAndOutOfRangeForms) {
  EXPECT_FALSE(is_valid_utf8("\xC0\xAF"));
  EXPECT_FALSE(is_valid_utf8("\xE0\x80\xAF"));
  EXPECT_FALSE(is_valid_utf8("\xED\xA0\x80"));
  EXPECT_FALSE(is_valid_utf8("\xF4\x90\x80\x80"));
  EXPECT_TRUE(is_valid_utf8("\xF0\x9F\x98\x80"));
  for (int b = 0; b < 256; ++b) {
    const std::string one(1, static_cast<char>(b));
    EXPECT_TRUE(is_valid_utf8(utf8_text(one))) << b;
  }
}
