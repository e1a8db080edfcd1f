#pragma once
// The bounds on the text fields a client names things with (docs/api.md, "Limits"): a name, a
// label or a file name is one line of at most 200 characters, notes at most 64 KiB. Text that a
// caller stores is served back in every list, plot and export: unbounded, one sample's name of
// 20 MiB made GET /api/samples answer 40 MiB; a control character made its SVG invalid XML.

#include <cstddef>
#include <string_view>

namespace hem::server {

struct TextFieldLimit {
  std::size_t max_length;  // in characters (code points), or in bytes when `in_bytes`
  bool in_bytes = false;
  bool multiline = false;  // line feed, return and tab allowed; otherwise tab alone
};

inline constexpr TextFieldLimit kNameLimit{200};                     // sample names, labels
inline constexpr TextFieldLimit kFileNameLimit{255};                 // as file systems allow
inline constexpr TextFieldLimit kNotesLimit{64 * 1024, true, true};  // notes

// Throws InvalidInput "<where>: <field> is 250 characters long, at most 200" or "<where>:
// <field> holds a control character (U+0001 at character 4); only tab is allowed" (tab, line
// feed and return in multiline fields). Control characters: U+0000-U+001F and U+007F.
void check_text_field(std::string_view value, std::string_view where, std::string_view field,
                      const TextFieldLimit& limit);

}  // namespace hem::server
