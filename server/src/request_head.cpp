#include "request_head.hpp"

#include <algorithm>
#include <array>

#include "hem/io/text.hpp"

namespace hem::server::http {
namespace {

constexpr std::string_view kCrlf = "\r\n";

bool is_digit(char ch) {
  return ch >= '0' && ch <= '9';
}

// RFC 9110's tchar: what a method or a header name is made of.
bool is_token_char(char ch) {
  if ((ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || is_digit(ch)) return true;
  return std::string_view("!#$%&'*+-.^_`|~").find(ch) != std::string_view::npos;
}

// A control character other than a tab (CR and LF included): never inside a line.
bool is_control(char ch) {
  const auto byte = static_cast<unsigned char>(ch);
  return (byte < 0x20 && byte != '\t') || byte == 0x7F;
}

std::string_view trim_spaces(std::string_view text) {
  while (!text.empty() && (text.front() == ' ' || text.front() == '\t'))
    text.remove_prefix(1);
  while (!text.empty() && (text.back() == ' ' || text.back() == '\t'))
    text.remove_suffix(1);
  return text;
}

bool equals_ignoring_case(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           const auto lower = [](char ch) {
             return ch >= 'A' && ch <= 'Z' ? static_cast<char>(ch - 'A' + 'a') : ch;
           };
           return lower(x) == lower(y);
         });
}

bool all_digits(std::string_view text, std::size_t max_digits) {
  return !text.empty() && text.size() <= max_digits &&
         std::all_of(text.begin(), text.end(), is_digit);
}

Refusal bad_request(std::string code, std::string message) {
  return Refusal{400, std::move(code), std::move(message)};
}

std::optional<Refusal> check_request_line(std::string_view line, RequestHead& head,
                                          const HeadLimits& limits) {
  if (line.size() > limits.max_request_line_bytes) {
    return Refusal{414, "uri_too_long",
                   "the request line is longer than " +
                       std::to_string(limits.max_request_line_bytes) + " bytes"};
  }
  const auto first_space = line.find(' ');
  const auto last_space = line.rfind(' ');
  if (first_space == std::string_view::npos || first_space == last_space) {
    return bad_request(
        "bad_request_line",
        "the request line must be METHOD TARGET HTTP/1.1, got '" + excerpt(line, 60) + "'");
  }
  const auto method = line.substr(0, first_space);
  const auto target = line.substr(first_space + 1, last_space - first_space - 1);
  const auto version = line.substr(last_space + 1);
  if (method.empty() || !std::all_of(method.begin(), method.end(), is_token_char) ||
      target.empty() || std::any_of(target.begin(), target.end(), [](char ch) {
        return ch == ' ' || is_control(ch) || ch == '\t';
      })) {
    return bad_request(
        "bad_request_line",
        "the request line must be METHOD TARGET HTTP/1.1, got '" + excerpt(line, 60) + "'");
  }
  // httplib's own list: it refuses any other method with a 400 and serves the rest of the head.
  constexpr std::array<std::string_view, 9> kMethods{
      "GET", "HEAD", "POST", "PUT", "DELETE", "OPTIONS", "PATCH", "TRACE", "CONNECT"};
  if (std::find(kMethods.begin(), kMethods.end(), method) == kMethods.end()) {
    return Refusal{400, "unknown_method",
                   "the method '" + excerpt(method, 24) + "' is not one the server knows"};
  }
  if (version != "HTTP/1.1" && version != "HTTP/1.0") {
    return Refusal{505, "http_version_not_supported",
                   "the server speaks HTTP/1.1 and HTTP/1.0, not '" + excerpt(version, 24) + "'"};
  }
  head.method = method;
  return std::nullopt;
}

std::optional<Refusal> check_header_line(std::string_view line, RequestHead& head,
                                         const HeadLimits& limits) {
  if (line.size() > limits.max_header_line_bytes) {
    return Refusal{
        431, "header_too_large",
        "a header line is longer than " + std::to_string(limits.max_header_line_bytes) + " bytes"};
  }
  if (line.front() == ' ' || line.front() == '\t') {
    return bad_request("bad_header", "a header line may not begin with a space (line folding)");
  }
  const auto colon = line.find(':');
  const auto name = line.substr(0, colon);
  if (colon == std::string_view::npos || name.empty() ||
      !std::all_of(name.begin(), name.end(), is_token_char)) {
    return bad_request("bad_header",
                       "a header line must be NAME: VALUE, got '" + excerpt(line, 40) + "'");
  }
  const auto value = trim_spaces(line.substr(colon + 1));
  if (std::any_of(value.begin(), value.end(), is_control)) {
    return bad_request("bad_header",
                       "the header " + excerpt(name, 40) + " holds a control character");
  }
  head.headers.emplace_back(name, value);
  return std::nullopt;
}

// The framing the headers give: one Content-Length of digits, no Transfer-Encoding, a body on
// POST, PUT and PATCH only, and a Range hem serves.
std::optional<Refusal> check_framing_headers(RequestHead& head, const HeadLimits& limits) {
  std::size_t lengths = 0;
  for (const auto& [name, value] : head.headers) {
    if (equals_ignoring_case(name, "Transfer-Encoding")) {
      return Refusal{411, "length_required",
                     "send the body with a Content-Length, not Transfer-Encoding"};
    }
    if (equals_ignoring_case(name, "Range")) {
      if (auto refusal = check_range_header(value, limits)) return refusal;
    }
    if (!equals_ignoring_case(name, "Content-Length")) continue;
    if (++lengths > 1)
      return bad_request("bad_content_length", "more than one Content-Length header");
    // Digits as sent: httplib would have percent-decoded "%35%36" to 56.
    if (!all_digits(value, 18)) {
      return bad_request(
          "bad_content_length",
          "Content-Length must be a whole number of bytes, got '" + excerpt(value, 24) + "'");
    }
    head.content_length = std::stoull(std::string(value));
  }
  const bool has_body_method =
      head.method == "POST" || head.method == "PUT" || head.method == "PATCH";
  if (head.content_length > 0 && !has_body_method) {
    // httplib leaves such a body unread (GET, HEAD) and reads the next request from it.
    return bad_request("body_not_allowed", head.method +
                                               " requests carry no body, and this one has " +
                                               std::to_string(head.content_length) + " bytes");
  }
  return std::nullopt;
}

}  // namespace

std::variant<RequestHead, Refusal> parse_request_head(std::string_view bytes,
                                                      const HeadLimits& limits) {
  RequestHead head;
  bool request_line = true;
  for (;;) {
    const auto end = bytes.find(kCrlf);
    const auto bare_lf = bytes.find('\n');
    if (end == std::string_view::npos || bare_lf < end) {
      return bad_request("bad_line_end", "every line of the request's head must end with CR LF");
    }
    const auto line = bytes.substr(0, end);
    bytes.remove_prefix(end + kCrlf.size());
    if (line.empty()) {
      if (request_line) return bad_request("bad_request_line", "the request line is empty");
      break;
    }
    if (line.find('\r') != std::string_view::npos) {
      return bad_request("bad_line_end", "a bare CR inside a line of the request's head");
    }
    auto refusal = request_line ? check_request_line(line, head, limits)
                                : check_header_line(line, head, limits);
    if (refusal) return *std::move(refusal);
    request_line = false;
  }
  if (auto refusal = check_framing_headers(head, limits)) return *std::move(refusal);
  return head;
}

std::optional<Refusal> check_body_length(std::size_t length, std::size_t max_body_bytes) {
  if (length <= max_body_bytes) return std::nullopt;
  return Refusal{413, "payload_too_large",
                 "the body (" + std::to_string(length) +
                     " bytes) is larger than the server accepts (" +
                     std::to_string(max_body_bytes) + " bytes)"};
}

std::optional<Refusal> check_range_header(std::string_view value, const HeadLimits& limits) {
  const auto refuse = [](std::string message) {
    return Refusal{416, "range_not_satisfiable", std::move(message)};
  };
  if (value.size() > limits.max_range_header_bytes) {
    return refuse("a Range header may be at most " + std::to_string(limits.max_range_header_bytes) +
                  " bytes long");
  }
  constexpr std::string_view kUnit = "bytes=";
  if (value.substr(0, kUnit.size()) != kUnit)
    return refuse("only byte ranges are served (bytes=...)");
  std::string_view rest = value.substr(kUnit.size());
  std::size_t ranges = 0;
  for (;;) {
    const auto comma = rest.find(',');
    const auto spec = trim_spaces(rest.substr(0, comma));
    const auto dash = spec.find('-');
    const auto first = spec.substr(0, dash);
    const auto last = dash == std::string_view::npos ? std::string_view{} : spec.substr(dash + 1);
    const bool well_formed = dash != std::string_view::npos && (!first.empty() || !last.empty()) &&
                             (first.empty() || all_digits(first, 18)) &&
                             (last.empty() || all_digits(last, 18));
    if (!well_formed) return refuse("the range '" + excerpt(spec, 40) + "' is not FIRST-LAST");
    if (!first.empty() && !last.empty() &&
        std::stoull(std::string(first)) > std::stoull(std::string(last))) {
      return refuse("the range '" + excerpt(spec, 40) + "' ends before it begins");
    }
    if (++ranges > limits.max_ranges) {
      return refuse("at most " + std::to_string(limits.max_ranges) +
                    " ranges may be asked at once");
    }
    if (comma == std::string_view::npos) break;
    rest.remove_prefix(comma + 1);
  }
  return std::nullopt;
}

}  // namespace hem::server::http
