// The REST API as a client reaches it: a real server on loopback gets the fuzzed request over a
// plain socket and must answer every one with 2xx or 4xx (never 5xx, never a dropped
// connection, never a crash or sanitizer report in any handler).
//
// The input is a request in a relaxed form, so that mutations land in what the handlers see
// (path, query, headers, body) rather than in HTTP framing:
//
//   METHOD TARGET            first line: method and request target (path and query), as sent
//   Name: value              header lines, up to the first empty line
//
//   body                     the rest, sent with its Content-Length
//
// The target adds "HTTP/1.1", Host, "Connection: close" and the Content-Length before the
// input's own headers (httplib takes the first of repeated headers) and drops the input's
// Content-Length and Transfer-Encoding, so that every request ends where its bytes end.

#include <algorithm>
#include <cctype>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>

#include "fuzz_check.hpp"
#include "loopback_server.hpp"
#include "raw_http.hpp"

namespace {

// The input's line up to '\n' (a '\r' before it dropped), consumed from `rest`.
std::string_view take_line(std::string_view& rest) {
  const auto end = rest.find('\n');
  std::string_view line = rest.substr(0, end);
  rest.remove_prefix(end == std::string_view::npos ? rest.size() : end + 1);
  if (line.ends_with('\r')) line.remove_suffix(1);
  return line;
}

// Content-Length and Transfer-Encoding are the target's: a body announced longer than sent
// would hold the connection until the server's read timeout, 10 s an input.
bool is_framing(std::string_view header) {
  const auto starts_with = [&](std::string_view name) {
    return header.size() >= name.size() &&
           std::equal(name.begin(), name.end(), header.begin(), [](char a, char b) {
             return a == std::tolower(static_cast<unsigned char>(b));
           });
  };
  return starts_with("content-length") || starts_with("transfer-encoding");
}

std::string request_of(std::string_view input) {
  std::string_view rest = input;
  const std::string_view request_line = take_line(rest);
  std::string headers;
  while (!rest.empty()) {
    const std::string_view header = take_line(rest);
    if (header.empty()) break;
    if (is_framing(header)) continue;
    headers.append(header).append("\r\n");
  }
  std::string request(request_line);
  request.append(" HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n");
  request.append("Content-Length: ").append(std::to_string(rest.size())).append("\r\n");
  request.append(headers).append("\r\n").append(rest);
  return request;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const auto* const server = new hem::fuzz::LoopbackServer();
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  const hem::fuzz::RawAnswer answer = hem::fuzz::exchange(server->port(), request_of(input));
  if (!answer.answered) {
    std::fprintf(stderr, "received: %.300s\n", answer.body.c_str());
    hem::fuzz::violated("the server sent no complete answer");
  }
  if (answer.status < 200 || answer.status >= 500) {
    std::fprintf(stderr, "HTTP %d: %.300s\n", answer.status, answer.body.c_str());
    hem::fuzz::violated("the server answered neither 2xx nor 4xx");
  }
  return 0;
}
