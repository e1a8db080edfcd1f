#include "hem_server/json_text.hpp"

#include <algorithm>

#include "hem/io/text.hpp"
#include "hem/support/error.hpp"

namespace hem::server {
namespace {

// A first pass over the text that builds nothing: it counts the values and the nesting and
// keeps the last key read, so that a document over budget is refused before any of it is
// built, and a number the parser cannot hold can be named by its key. The document is then
// built by nlohmann's plain parser. Not by its callback parser: that one, after each object,
// searches the enclosing container for a discarded value to erase, so a list of n objects
// cost n^2 / 2 steps (300,000 empty objects, 878 KiB: 15 s).
class JsonPrescan final : public nlohmann::json::json_sax_t {
 public:
  explicit JsonPrescan(std::string_view what) : what_(what) {}

  bool null() override { return value(); }
  bool boolean(bool) override { return value(); }
  bool number_integer(number_integer_t) override { return value(); }
  bool number_unsigned(number_unsigned_t) override { return value(); }
  bool number_float(number_float_t, const string_t&) override { return value(); }
  bool string(string_t&) override { return value(); }
  bool binary(binary_t&) override { return value(); }
  bool start_object(std::size_t) override { return open(); }
  bool key(string_t& key) override {
    last_key_ = key;
    return true;
  }
  bool end_object() override { return close(); }
  bool start_array(std::size_t) override { return open(); }
  bool end_array() override { return close(); }

  bool parse_error(std::size_t, const std::string&,
                   const nlohmann::json::exception& error) override {
    const std::string_view message = error.what();
    if (error.id == kNumberOverflow) {
      // A literal beyond the double range (1e400): "number overflow parsing '1e400'".
      const auto reason = message.substr(std::min(message.find("] ") + 2, message.size()));
      throw InvalidInput(std::string(what_) + ": " +
                         (last_key_.empty() ? std::string("a value") : excerpt(last_key_, 60)) +
                         " must be a finite number (" + excerpt(reason, 100) + ")");
    }
    // A syntax error. The message quotes the last token read, which may be long or not UTF-8.
    throw InvalidInput(std::string(what_) + " is not valid JSON: " + excerpt(message, 160));
  }

 private:
  static constexpr int kNumberOverflow = 406;  // nlohmann's out_of_range.406

  bool value() {
    if (++values_ > kMaxJsonValues) {
      throw JsonTooLarge(std::string(what_) + " holds more than " + std::to_string(kMaxJsonValues) +
                         " values (numbers, strings, lists, objects...), the most hem reads");
    }
    if (depth_ > kMaxJsonDepth) {
      throw InvalidInput(std::string(what_) + " nests deeper than " +
                         std::to_string(kMaxJsonDepth) + " levels");
    }
    return true;
  }
  bool open() {
    value();
    ++depth_;
    return true;
  }
  bool close() {
    --depth_;
    return true;
  }

  std::string_view what_;
  std::string last_key_;
  std::size_t values_ = 0;
  int depth_ = 0;
};

}  // namespace

nlohmann::json parse_json(std::string_view text, std::string_view what) {
  JsonPrescan prescan(what);
  nlohmann::json::sax_parse(text.begin(), text.end(), &prescan);
  // Checked above: the text is valid JSON within budget, so this parse cannot fail.
  return nlohmann::json::parse(text.begin(), text.end());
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
