#include "hem_server/json_text.hpp"

#include <algorithm>

#include "hem/io/text.hpp"
#include "hem/support/error.hpp"

namespace hem::server {

nlohmann::json parse_json(std::string_view text, std::string_view what) {
  // The callback sees the depth of every value before it is built; stopping there keeps the
  // document, its copies and its destruction shallow. It also keeps the last key read, so that
  // a number the parser cannot hold can be named by its key.
  std::string last_key;
  const nlohmann::json::parser_callback_t limit_depth =
      [what, &last_key](int depth, nlohmann::json::parse_event_t event, nlohmann::json& parsed) {
        if (depth > kMaxJsonDepth) {
          throw InvalidInput(std::string(what) + " nests deeper than " +
                             std::to_string(kMaxJsonDepth) + " levels");
        }
        if (event == nlohmann::json::parse_event_t::key) last_key = parsed.get<std::string>();
        return true;
      };
  try {
    return nlohmann::json::parse(text.begin(), text.end(), limit_depth);
  } catch (const nlohmann::json::out_of_range& e) {
    // A literal beyond the double range (1e400): "number overflow parsing '1e400'".
    const std::string_view message = e.what();
    const auto reason = message.substr(std::min(message.find("] ") + 2, message.size()));
    throw InvalidInput(std::string(what) + ": " +
                       (last_key.empty() ? std::string("a value") : excerpt(last_key, 60)) +
                       " must be a finite number (" + excerpt(reason, 100) + ")");
  } catch (const nlohmann::json::exception& e) {
    // A syntax error. The message quotes the last token read, which may be long or not UTF-8.
    throw InvalidInput(std::string(what) + " is not valid JSON: " + excerpt(e.what(), 160));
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
