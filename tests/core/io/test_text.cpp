// UTF-8 validity and bounded excerpts of outside text (core/src/io/text.cpp).

#include "hem/io/text.hpp"

#include <gtest/gtest.h>

#include "hem_test.hpp"

namespace hem {
namespace {

TEST(Utf8, AcceptsAsciiAndWellFormedSequences) {
  EXPECT_TRUE(is_valid_utf8("k_n_per_mm"));
  EXPECT_TRUE(is_valid_utf8("M\xC3\xBCller, \xE2\x80\x94 \xF0\x9F\x98\x80"));  // ü, em dash, emoji
  EXPECT_TRUE(is_valid_utf8(""));
}

TEST(Utf8, FindsTheFirstIllFormedByte) {
  EXPECT_EQ(first_invalid_utf8("M\xFCller"), 1u);           // latin-1 ü
  EXPECT_EQ(first_invalid_utf8("ab\xC3"), 2u);              // cut sequence
  EXPECT_EQ(first_invalid_utf8("\xC0\xAE"), 0u);            // overlong '.'
  EXPECT_EQ(first_invalid_utf8("x\xE0\x80\xAF"), 1u);       // overlong '/'
  EXPECT_EQ(first_invalid_utf8("\xED\xA0\x80"), 0u);        // a surrogate
  EXPECT_EQ(first_invalid_utf8("ok\xF4\x90\x80\x80"), 2u);  // above U+10FFFF
  EXPECT_EQ(first_invalid_utf8("\xE2\x80\x94\xFF"), 3u);
}

TEST(Utf8, ReplacesIllFormedBytes) {
  EXPECT_EQ(to_valid_utf8("a\xFF"
                          "b"),
            "a\xEF\xBF\xBD"
            "b");
  EXPECT_TRUE(is_valid_utf8(to_valid_utf8("\xC0\xAE\xE0\x80\xAF\xFF\xFE")));
}

TEST(Utf8, RequireNamesTheByteAndOffset) {
  const std::string message = test::invalid_input_message([] { require_utf8("ab\xE4", "field"); });
  EXPECT_TRUE(test::contains(message, "field is not valid UTF-8 (byte 0xE4 at offset 2"));
  EXPECT_NO_THROW(require_utf8("\xC3\xA4", "field"));
}

TEST(Excerpt, BoundsLongTextOnACharacterBoundary) {
  EXPECT_EQ(excerpt("short"), "short");
  const std::string long_text(10'000'000, 'x');
  EXPECT_EQ(excerpt(long_text, 10), "xxxxxxxxxx...");
  // Ten bytes would cut the third 'ä' (two bytes each) in half: the excerpt stops before it.
  const std::string umlauts = "\xC3\xA4\xC3\xA4\xC3\xA4\xC3\xA4\xC3\xA4\xC3\xA4";
  EXPECT_EQ(excerpt(umlauts, 5), "\xC3\xA4\xC3\xA4...");
  EXPECT_TRUE(is_valid_utf8(excerpt(umlauts, 5)));
}

}  // namespace
}  // namespace hem
