#include "decimal_text.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <string>
#include <system_error>

namespace hem::decimal_text {
namespace {

DecimalParse parse_plain(std::string_view text, double& value) {
  const char* const end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec == std::errc::result_out_of_range) return DecimalParse::out_of_range;
  if (ec != std::errc{} || ptr != end) return DecimalParse::not_a_number;
  if (!std::isfinite(value)) return DecimalParse::not_finite;
  return DecimalParse::ok;
}

}  // namespace

DecimalParse parse_decimal(std::string_view text, int decimal_exponent, double& value) {
  // C's strtod accepts a leading '+'; std::from_chars does not.
  if (!text.empty() && text.front() == '+') {
    text.remove_prefix(1);
    if (text.empty() || text.front() == '+' || text.front() == '-') {
      return DecimalParse::not_a_number;
    }
  }
  if (decimal_exponent == 0) return parse_plain(text, value);

  const auto e = text.find_first_of("eE");
  const std::string_view mantissa = text.substr(0, e);
  long long exponent = 0;
  if (e != std::string_view::npos) {
    std::string_view exponent_text = text.substr(e + 1);
    if (!exponent_text.empty() && exponent_text.front() == '+') exponent_text.remove_prefix(1);
    const char* const end = exponent_text.data() + exponent_text.size();
    const auto [ptr, ec] = std::from_chars(exponent_text.data(), end, exponent);
    if (exponent_text.empty() || ptr != end ||
        (ec != std::errc{} && ec != std::errc::result_out_of_range)) {
      return DecimalParse::not_a_number;
    }
    // An exponent beyond long long: the number is far beyond any double, as 1e400 is.
    if (ec == std::errc::result_out_of_range) return DecimalParse::out_of_range;
    // Beyond this every double overflows or underflows anyway; keeps the sum below in range.
    exponent = std::clamp(exponent, -100000LL, 100000LL);
  }
  constexpr std::size_t kExponentRoom = 24;
  char stack_buffer[128];
  std::string heap_buffer;
  char* buffer = stack_buffer;
  if (mantissa.size() + kExponentRoom > sizeof stack_buffer) {
    heap_buffer.resize(mantissa.size() + kExponentRoom);
    buffer = heap_buffer.data();
  }
  std::memcpy(buffer, mantissa.data(), mantissa.size());
  char* cursor = buffer + mantissa.size();
  *cursor++ = 'e';
  cursor = std::to_chars(cursor, cursor + kExponentRoom - 1, exponent + decimal_exponent).ptr;
  const DecimalParse result =
      parse_plain({buffer, static_cast<std::size_t>(cursor - buffer)}, value);
  if (result == DecimalParse::not_a_number) {
    // "inf" or "nan" do not take an exponent: say what they are rather than "not a number".
    double unscaled = 0;
    if (parse_plain(text, unscaled) == DecimalParse::not_finite) return DecimalParse::not_finite;
  }
  return result;
}

}  // namespace hem::decimal_text
