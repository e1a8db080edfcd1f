#pragma once
// What every request must satisfy before a handler sees it, in the order it is checked: its
// framing (a body the server can read safely), the Host it names (DNS rebinding), text that is
// UTF-8, the token for writes, and a content type a web page cannot send without asking
// (simple-request CSRF). Each refusal is a status, a code and a message for the API's error;
// the connection closes after it, since the request's body (if any) is left unread.

#include <httplib.h>

#include <optional>
#include <string>
#include <string_view>

#include "hem_server/http_server.hpp"
#include "refusal.hpp"

namespace hem::server::http {

// Content-Length once, in decimal digits, at most `max_body_bytes`; required on POST, PUT and
// PATCH; no Transfer-Encoding (httplib would read a chunked body without a size limit).
std::optional<Refusal> check_framing(const httplib::Request& req, std::size_t max_body_bytes);

// The host name of a Host header ("[::1]:8080" -> "::1", "Example.org:80" -> "example.org").
std::string host_name_of(std::string_view host_header);

// Whether `host_header` names this server: a loopback name, options.host, one of
// options.allowed_hosts, or anything when listening on a wildcard address with none allowed.
bool host_allowed(std::string_view host_header, const ServerOptions& options);

// Equal in a time that depends on the lengths only, not on where the texts differ.
bool constant_time_equal(std::string_view a, std::string_view b);

// `ranges` (as httplib parsed them) made explicit for a body of `size` bytes: suffixes and open
// ends resolved, ends cut to the body. A 416 if one begins beyond the body or, together, they ask
// for more bytes than the body has (a multipart answer is built in memory).
std::optional<Refusal> fit_ranges(httplib::Ranges& ranges, std::size_t size);

// All of the checks above for `req` (and the path and query's UTF-8), or nothing.
std::optional<Refusal> check_request(const httplib::Request& req, const ServerOptions& options);

}  // namespace hem::server::http
