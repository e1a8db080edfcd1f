#include "hem_server/text_fields.hpp"

#include <cstdio>
#include <string>

#include "hem/support/error.hpp"

namespace hem::server {

void check_text_field(std::string_view value, std::string_view where, std::string_view field,
                      const TextFieldLimit& limit) {
  const std::string prefix = std::string(where) + ": " + std::string(field);
  std::size_t characters = 0;
  for (const char c : value) {
    const auto byte = static_cast<unsigned char>(c);
    if ((byte & 0xC0) != 0x80) ++characters;  // not a continuation byte: a character begins
    const bool allowed_space = c == '\t' || (limit.multiline && (c == '\n' || c == '\r'));
    if ((byte < 0x20 || byte == 0x7F) && !allowed_space) {
      char code[8];
      std::snprintf(code, sizeof code, "U+%04X", static_cast<unsigned>(byte));
      throw InvalidInput(prefix + " holds a control character (" + code + " at character " +
                         std::to_string(characters) + "); only " +
                         (limit.multiline ? "tab, line feed and return are" : "tab is") +
                         " allowed");
    }
  }
  const std::size_t length = limit.in_bytes ? value.size() : characters;
  if (length > limit.max_length) {
    throw InvalidInput(prefix + " is " + std::to_string(length) +
                       (limit.in_bytes ? " bytes" : " characters") + " long, at most " +
                       std::to_string(limit.max_length));
  }
}

}  // namespace hem::server
