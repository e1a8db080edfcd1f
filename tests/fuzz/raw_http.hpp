#pragma once
// One HTTP exchange over a plain loopback socket: the request's bytes go out exactly as given
// (no client library tidies them), the answer is read until it is complete.

#include <string>
#include <string_view>

namespace hem::fuzz {

struct RawAnswer {
  bool answered = false;  // a complete status line came back
  int status = 0;         // the final status (interim 1xx answers skipped)
  std::string body;       // everything after the final answer's head
};

// Sends `request` and reads the answer until it is complete (its Content-Length), the server
// closes the connection or `timeout_s` passes without a byte.
RawAnswer exchange(int port, std::string_view request, int timeout_s = 30);

// "METHOD target" with headers and body: the request text of a client that closes afterwards.
std::string http_request(std::string_view method, std::string_view target,
                         std::string_view content_type = {}, std::string_view body = {});

}  // namespace hem::fuzz
