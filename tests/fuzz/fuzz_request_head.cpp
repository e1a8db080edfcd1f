// hem's reading of a request's head (server/src/request_head.hpp), which stands between the
// socket and httplib, and its bounds on ranges (fit_ranges, request_guard.hpp). Any bytes must
// be taken apart or refused, never a crash, an exception or a sanitizer report, and what is
// accepted must be safe to hand httplib: a known method, a Content-Length of digits, no body on
// a method without one, header values without CR, LF or NUL, a Range of at most 8 ranges in
// 200 bytes (httplib matches it with a recursive std::regex). A Range accepted, as httplib then
// parses it, fitted to a body of the input's length: within the body and, for several ranges,
// no more bytes than it has.
//
// The input is a head; "\r\n\r\n" is appended so that it always ends (a head that never ends is
// the poller's, not this parser's).

#include <httplib.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <variant>

#include "fuzz_check.hpp"
#include "request_guard.hpp"
#include "request_head.hpp"

namespace {

using hem::fuzz::check;

void check_accepted(const hem::server::http::RequestHead& head) {
  const bool has_body_method =
      head.method == "POST" || head.method == "PUT" || head.method == "PATCH";
  check(has_body_method || head.content_length == 0, "a body accepted on " + head.method);
  check(head.content_length < 1'000'000'000'000'000'000ULL, "a Content-Length of 19 digits");
  for (const auto& [name, value] : head.headers) {
    check(!name.empty() && name.find_first_of(" \t\r\n:") == std::string::npos,
          "a header name with a space, colon or line end");
    check(value.find_first_of(std::string_view("\r\n\0", 3)) == std::string::npos,
          "a header value with CR, LF or NUL");
  }
}

void check_fitted_ranges(const std::string& range, std::size_t body_size) {
  httplib::Ranges ranges;
  if (!httplib::detail::parse_range_header(range, ranges)) return;
  check(ranges.size() <= 8, "more than 8 ranges passed check_range_header");
  if (hem::server::http::fit_ranges(ranges, body_size)) return;
  std::size_t bytes = 0;
  for (const auto& [first, last] : ranges) {
    check(first >= 0 && first <= last && static_cast<std::size_t>(last) < body_size,
          "a fitted range outside the body");
    bytes += static_cast<std::size_t>(last - first + 1);
  }
  check(ranges.size() <= 1 || bytes <= body_size, "fitted ranges ask for more than the body");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  const auto parsed = hem::server::http::parse_request_head(std::string(input) + "\r\n\r\n");
  if (const auto* head = std::get_if<hem::server::http::RequestHead>(&parsed)) {
    check_accepted(*head);
    for (const auto& [name, value] : head->headers) {
      if (name == "Range") check_fitted_ranges(value, size);
    }
  } else {
    const auto& refusal = std::get<hem::server::http::Refusal>(parsed);
    check(refusal.status >= 400 && refusal.status < 506 && !refusal.message.empty(),
          "a refusal without a 4xx status or a message");
  }
  // The Range check alone, on the whole input as a header's value.
  if (!hem::server::http::check_range_header(input)) check_fitted_ranges(std::string(input), 4096);
  return 0;
}
