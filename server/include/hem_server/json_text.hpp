#pragma once
// JSON text in and out of hem, the one way: parsing bounds the nesting depth (a deeply nested
// document would otherwise recurse in copies and messages until the stack overflows) and
// serialising never throws on text that is not UTF-8 (it is replaced by U+FFFD), so no answer
// and no error message can kill the server or the CLI.

#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "hem/support/error.hpp"

namespace hem::server {

// How deep a document may nest: hem's own documents nest 4 levels at most.
inline constexpr int kMaxJsonDepth = 64;
// How many values (each number, string, list and object counts one) a document may hold: the
// largest of hem's requests, POST /api/simulate with a list of 200,000 frequencies (its
// equivalent-linear limit), holds 200,010.
inline constexpr std::size_t kMaxJsonValues = 250'000;

// A document over kMaxJsonValues: HTTP 413, CLI exit 2.
class JsonTooLarge : public InvalidInput {
 public:
  using InvalidInput::InvalidInput;
};

// Parses `text` in time linear in its length; throws InvalidInput "<what> is not valid JSON:
// ..." (the parser's message, bounded), "<what>: KEY must be a finite number (number overflow
// ...)" (1e400) or "<what> nests deeper than 64 levels", JsonTooLarge "<what> holds more than
// 250000 values ...".
nlohmann::json parse_json(std::string_view text, std::string_view what);

// Compact (indent < 0) or indented text; ill-formed UTF-8 in strings becomes U+FFFD.
std::string dump_json(const nlohmann::json& value, int indent = -1);

// What a message may quote of a value: short values as JSON, containers by their size
// ("a list of 1000000 items"), never more than 60 bytes.
std::string json_excerpt(const nlohmann::json& value);

}  // namespace hem::server
