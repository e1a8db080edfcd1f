#include "hem_server/json_text.hpp"

#include "hem/error.hpp"
#include "hem/text.hpp"

namespace hem::server {

nlohmann::json parse_json(std::string_view text, std::string_view what) {
  // The callback sees the depth of every value before it is built; stopping there keeps the
  // document, its copies and its destruction shallow.
  const nlohmann::json::parser_callback_t limit_depth =
      [what](int depth, nlohmann::json::parse_event_t, nlohmann::json&) {
        if (depth > kMaxJsonDepth) {
          throw InvalidInput(std::string(what) + " nests deeper than " +
                             std::to_string(kMaxJsonDepth) + " levels");
        }
        return true;
      };
  try {
    return nlohmann::json::parse(text.begin(), text.end(), limit_depth);
  } catch (const nlohmann::json::parse_error& e) {
    // The parser's message quotes the last token read, which may be long or not UTF-8.
    throw InvalidInput(std::string(what) + " is not valid JSON: " + excerpt(e.what(), 160));
  } catch (const nlohmann::json::out_of_range& e) {
    // A number beyond a double (1e400): the parser throws out_of_range 406, not parse_error.
    throw InvalidInput(std::string(what) + " has a number out of range: " + excerpt(e.what(), 160));
  }
}

std::string dump_json(const nlohmann::json& value, int indent) {
  return value.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace);
}

std::string json_excerpt(const nlohmann::json& value) {
  if (value.is_array()) return "a list of " + std::to_string(value.size()) + " items";
  if (value.is_object()) return "an object of " + std::to_string(value.size()) + " keys";
  return excerpt(dump_json(value), 60);
}

}  // namespace hem::server
