#pragma once
// Text that comes from outside (file names, CSV fields, request paths) on its way into messages,
// JSON and the database: UTF-8 validity and bounded excerpts. Every answer hem gives must be
// valid UTF-8 (a JSON serialiser throws on anything else) and no error may echo a whole input.

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace hem {

// The offset of the first byte that does not belong to a well-formed UTF-8 sequence (overlong
// forms, surrogates and code points above U+10FFFF are ill-formed, as RFC 3629 says), or
// nothing when all of `text` is valid.
std::optional<std::size_t> first_invalid_utf8(std::string_view text);

inline bool is_valid_utf8(std::string_view text) {
  return !first_invalid_utf8(text).has_value();
}

// The characters of UTF-8 text (the bytes that do not continue a sequence): the width of a
// table's cell, the length of a search.
inline std::size_t utf8_length(std::string_view text) {
  std::size_t n = 0;
  for (const char c : text)
    n += (static_cast<unsigned char>(c) & 0xC0) != 0x80;
  return n;
}

// `text` with every ill-formed byte replaced by U+FFFD, for messages and logs.
std::string to_valid_utf8(std::string_view text);

// At most `max_bytes` of `text` (cut on a character boundary, "..." appended when cut), valid
// UTF-8: what an error message may quote of a user's input.
std::string excerpt(std::string_view text, std::size_t max_bytes = 80);

// 'text' cut to 40 bytes (excerpt): how a CSV field appears in a message.
std::string quoted(std::string_view text);

// Throws InvalidInput("<what> is not valid UTF-8 (byte 0xE4 at offset 12)") unless `text` is.
void require_utf8(std::string_view text, std::string_view what);

}  // namespace hem
