#include "request_guard.hpp"

#include <algorithm>
#include <cctype>

#include "hem/io/text.hpp"
#include "request_head.hpp"

namespace hem::server::http {

std::optional<Refusal> check_framing(const httplib::Request& req, std::size_t max_body_bytes) {
  if (req.has_header("Transfer-Encoding")) {
    return Refusal{411, "length_required",
                   "send the body with a Content-Length, not Transfer-Encoding"};
  }
  const std::size_t lengths = req.get_header_value_count("Content-Length");
  if (lengths > 1) {
    return Refusal{400, "bad_content_length", "more than one Content-Length header"};
  }
  const bool has_body_method = req.method == "POST" || req.method == "PUT" || req.method == "PATCH";
  if (lengths == 0) {
    if (has_body_method) {
      return Refusal{411, "length_required", req.method + " needs a Content-Length header"};
    }
    return std::nullopt;
  }
  const std::string text = req.get_header_value("Content-Length");
  const bool digits =
      !text.empty() && text.size() <= 19 &&
      std::all_of(text.begin(), text.end(), [](unsigned char ch) { return std::isdigit(ch) != 0; });
  if (!digits) {
    return Refusal{
        400, "bad_content_length",
        "Content-Length must be a whole number of bytes, got '" + excerpt(text, 24) + "'"};
  }
  return check_body_length(std::stoull(text), max_body_bytes);
}

std::string host_name_of(std::string_view host_header) {
  std::string_view name = host_header;
  if (!name.empty() && name.front() == '[') {
    const auto end = name.find(']');
    name = end == std::string_view::npos ? name.substr(1) : name.substr(1, end - 1);
  } else if (const auto colon = name.find(':');
             colon != std::string_view::npos &&
             name.find(':', colon + 1) == std::string_view::npos) {
    name = name.substr(0, colon);
  }
  std::string lower(name);
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
  if (!lower.empty() && lower.back() == '.') lower.pop_back();  // "localhost." is localhost
  return lower;
}

bool host_allowed(std::string_view host_header, const ServerOptions& options) {
  const std::string name = host_name_of(host_header);
  if (name.empty()) return false;
  if (is_loopback_host(name) || name == host_name_of(options.host)) return true;
  for (const auto& allowed : options.allowed_hosts) {
    if (name == host_name_of(allowed)) return true;
  }
  const bool wildcard = options.host == "0.0.0.0" || options.host == "::";
  return wildcard && options.allowed_hosts.empty();
}

bool constant_time_equal(std::string_view a, std::string_view b) {
  unsigned char difference = a.size() == b.size() ? 0 : 1;
  const std::size_t n = std::max(a.size(), b.size());
  for (std::size_t i = 0; i < n; ++i) {
    const auto x = static_cast<unsigned char>(i < a.size() ? a[i] : 0);
    const auto y = static_cast<unsigned char>(i < b.size() ? b[i] : 0);
    difference = static_cast<unsigned char>(difference | (x ^ y));
  }
  return difference == 0;
}

std::optional<Refusal> fit_ranges(httplib::Ranges& ranges, std::size_t size) {
  const auto refuse = [&](std::string message) {
    return Refusal{416, "range_not_satisfiable", std::move(message)};
  };
  const auto length = static_cast<ssize_t>(size);
  std::size_t asked = 0;
  for (auto& [first, last] : ranges) {
    if (first < 0) {  // the last `last` bytes
      first = std::max<ssize_t>(0, length - last);
      last = length - 1;
    } else if (last < 0 || last >= length) {
      last = length - 1;
    }
    if (first >= length || last < first) {
      return refuse("a range begins at or beyond the end of the file (" + std::to_string(size) +
                    " bytes)");
    }
    asked += static_cast<std::size_t>(last - first + 1);
  }
  if (ranges.size() > 1 && asked > size) {
    return refuse("the ranges ask for " + std::to_string(asked) + " bytes of a file of " +
                  std::to_string(size) + ": overlapping ranges are not served");
  }
  return std::nullopt;
}

std::optional<Refusal> check_request(const httplib::Request& req, const ServerOptions& options) {
  if (auto refusal = check_framing(req, options.max_body_bytes)) return refusal;

  if (!req.has_header("Host") || !host_allowed(req.get_header_value("Host"), options)) {
    return Refusal{421, "unknown_host",
                   "the Host header must name this server (" + excerpt(options.host, 64) +
                       ", a loopback name, or a name given with --allowed-host)"};
  }

  // Paths and query values end up in answers, logs and the database: UTF-8 only.
  if (!is_valid_utf8(req.path)) {
    return Refusal{400, "bad_path", "the path is not valid UTF-8 once decoded"};
  }
  for (const auto& [key, value] : req.params) {
    if (!is_valid_utf8(key) || !is_valid_utf8(value)) {
      return Refusal{
          400, "bad_query",
          "the query parameter '" + excerpt(key, 40) + "' is not valid UTF-8 once decoded"};
    }
  }

  const bool write = req.method != "GET" && req.method != "HEAD" && req.method != "OPTIONS";
  if (!write) return std::nullopt;
  if (options.api_token &&
      !constant_time_equal(req.get_header_value("Authorization"), "Bearer " + *options.api_token)) {
    return Refusal{401, "unauthorized",
                   "writes need the header Authorization: Bearer <HEM_API_TOKEN>"};
  }
  // A page on any site may POST text/plain, form data or nothing to loopback without asking
  // (a CORS simple request); JSON and CSV need a preflight, which hem never grants.
  if (req.method != "DELETE") {
    const std::string type = req.get_header_value("Content-Type");
    const auto is = [&](std::string_view media) {
      return type.compare(0, media.size(), media) == 0 &&
             (type.size() == media.size() || type[media.size()] == ';' ||
              type[media.size()] == ' ');
    };
    if (!is("application/json") && !is("text/csv")) {
      return Refusal{
          415, "unsupported_media_type",
          "writes must be sent as application/json or text/csv, got '" + excerpt(type, 60) + "'"};
    }
  }
  return std::nullopt;
}

}  // namespace hem::server::http
