#pragma once
// A request's line and headers as hem reads them, before httplib does, and what hem refuses in
// them. httplib 0.11 takes too much on trust where a request's framing is concerned:
//  - it percent-decodes every header value, so "Content-Length: %35%36" framed a body of 56
//    bytes and a token containing %XX could never match;
//  - it leaves a body on GET, HEAD or OPTIONS unread, and reads the next request from it (a GET
//    carrying "DELETE /api/samples/1 HTTP/1.1" deleted sample 1);
//  - after a request line it refuses, it reads the rest of that head as the next request;
//  - it matches the Range header with std::regex (recursive: a long header overflows a
//    worker's stack) and builds a multipart answer of every range in memory (1000 ranges of a
//    10 MB answer: 10 GB).
// So the connection layer hands httplib only heads that this parser accepts, and httplib's
// Request gets the header values as they were sent.

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "refusal.hpp"

namespace hem::server::http {

struct HeadLimits {
  // The request line, and each header line (httplib's own limits: 414 and 431 beyond).
  std::size_t max_request_line_bytes = 8192;
  std::size_t max_header_line_bytes = 8192;
  // A Range header asks for at most this many ranges, in at most this many bytes (416 beyond).
  std::size_t max_ranges = 8;
  std::size_t max_range_header_bytes = 200;
};

struct RequestHead {
  std::string method;
  // The body's length (0 without Content-Length; a request with a body on a method that has
  // none is refused).
  std::size_t content_length = 0;
  // Each header line's name and value as sent: not percent-decoded, spaces around the value
  // trimmed.
  std::vector<std::pair<std::string, std::string>> headers;
};

// The head at the start of `bytes`, which must hold it whole (up to and including its blank
// line), or why it is refused. Nothing in it is percent-decoded.
std::variant<RequestHead, Refusal> parse_request_head(std::string_view bytes,
                                                      const HeadLimits& limits = {});

// A 413 if a body of `length` bytes is larger than `max_body_bytes`.
std::optional<Refusal> check_body_length(std::size_t length, std::size_t max_body_bytes);

// Whether a Range header's value asks for byte ranges hem serves: "bytes=" and at most
// limits.max_ranges ranges FIRST-LAST, FIRST- or -SUFFIX (digits only), within
// limits.max_range_header_bytes.
std::optional<Refusal> check_range_header(std::string_view value, const HeadLimits& limits = {});

}  // namespace hem::server::http
