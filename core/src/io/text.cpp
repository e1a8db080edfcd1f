#include "hem/io/text.hpp"

#include <cstdint>
#include <cstdio>

#include "hem/support/error.hpp"

namespace hem {
namespace {

// The length of the well-formed sequence at `i`, or 0 if the byte there starts none
// (Table 3-7 of the Unicode standard: the second byte's range depends on the first).
std::size_t sequence_length(std::string_view text, std::size_t i) {
  const auto byte = [&](std::size_t k) { return static_cast<std::uint8_t>(text[k]); };
  const std::uint8_t b0 = byte(i);
  if (b0 < 0x80) return 1;
  std::size_t length = 0;
  std::uint8_t lo = 0x80, hi = 0xBF;
  if (b0 >= 0xC2 && b0 <= 0xDF) {
    length = 2;
  } else if (b0 >= 0xE0 && b0 <= 0xEF) {
    length = 3;
    if (b0 == 0xE0) lo = 0xA0;  // no overlong forms
    if (b0 == 0xED) hi = 0x9F;  // no surrogates
  } else if (b0 >= 0xF0 && b0 <= 0xF4) {
    length = 4;
    if (b0 == 0xF0) lo = 0x90;  // no overlong forms
    if (b0 == 0xF4) hi = 0x8F;  // nothing above U+10FFFF
  } else {
    return 0;
  }
  if (i + length > text.size()) return 0;
  if (byte(i + 1) < lo || byte(i + 1) > hi) return 0;
  for (std::size_t k = 2; k < length; ++k) {
    if (byte(i + k) < 0x80 || byte(i + k) > 0xBF) return 0;
  }
  return length;
}

}  // namespace

std::optional<std::size_t> first_invalid_utf8(std::string_view text) {
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t length = sequence_length(text, i);
    if (length == 0) return i;
    i += length;
  }
  return std::nullopt;
}

std::string to_valid_utf8(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t length = sequence_length(text, i);
    if (length == 0) {
      out += "\xEF\xBF\xBD";
      ++i;
    } else {
      out.append(text.substr(i, length));
      i += length;
    }
  }
  return out;
}

std::string excerpt(std::string_view text, std::size_t max_bytes) {
  if (text.size() <= max_bytes) return to_valid_utf8(text);
  std::size_t cut = max_bytes;
  // Back up to a character boundary (never inside a continuation byte).
  while (cut > 0 && (static_cast<std::uint8_t>(text[cut]) & 0xC0) == 0x80)
    --cut;
  return to_valid_utf8(text.substr(0, cut)) + "...";
}

void require_utf8(std::string_view text, std::string_view what) {
  const auto offset = first_invalid_utf8(text);
  if (!offset) return;
  char byte[8];
  std::snprintf(byte, sizeof byte, "0x%02X",
                static_cast<unsigned>(static_cast<std::uint8_t>(text[*offset])));
  throw InvalidInput(std::string(what) + " is not valid UTF-8 (byte " + byte + " at offset " +
                     std::to_string(*offset) + "; save it as UTF-8)");
}

// Built by appending: GCC 12 warns falsely (-Wrestrict) on "'" + std::string.
std::string quoted(std::string_view text) {
  constexpr std::size_t kMaxShown = 40;
  std::string result(1, '\'');
  result.append(excerpt(text, kMaxShown)).push_back('\'');
  return result;
}

}  // namespace hem
