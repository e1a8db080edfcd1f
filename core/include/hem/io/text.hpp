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
