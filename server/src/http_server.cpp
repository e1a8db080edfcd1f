#include "hem_server/http_server.hpp"

#include <arpa/inet.h>
#include <sys/socket.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <ctime>
#include <fstream>
#include <mutex>
#include <ostream>
#include <utility>

#include "api_common.hpp"
#include "connection_server.hpp"
#include "hem/io/text.hpp"
#include "hem/support/error.hpp"
#include "hem/support/step_budget.hpp"
#include "hem/support/thread_pool.hpp"
#include "hem_db/error.hpp"
#include "hem_server/json_text.hpp"
#include "http_common.hpp"
#include "request_guard.hpp"
#include "services/not_identifiable.hpp"

namespace hem::server {
namespace http {

void send_json(httplib::Response& res, const nlohmann::json& body, int status) {
  res.status = status;
  res.set_content(dump_json(body), "application/json");
}

// httplib writes the body straight from the shared string, which stays alive until then even if
// the cache lets it go: no copy of 61 kB into res.body per GET frf (memmove fell from 1.7 % to
// 0.4 % of the server's CPU under load).
void send_shared(httplib::Response& res, std::shared_ptr<const std::string> body,
                 const std::string& content_type) {
  res.status = 200;
  const std::size_t size = body->size();
  res.set_content_provider(
      size, content_type,
      [body = std::move(body)](std::size_t offset, std::size_t length, httplib::DataSink& sink) {
        return sink.write(body->data() + offset, length);
      });
}

void send_error(httplib::Response& res, int status, const std::string& code,
                const std::string& message) {
  send_json(res, {{"error", {{"code", code}, {"message", message}}}}, status);
}

nlohmann::json json_body(const httplib::Request& req) {
  const std::string type = req.get_header_value("Content-Type");
  if (type.rfind("application/json", 0) != 0) {
    throw HttpError(415, "unsupported_media_type",
                    "the body must be application/json, got '" + excerpt(type, 60) + "'");
  }
  try {
    return parse_json(req.body, "the body");
  } catch (const JsonTooLarge& e) {
    throw HttpError(413, "too_many_values", e.what());
  } catch (const InvalidInput& e) {
    throw HttpError(400, "invalid_json", e.what());
  }
}

long long path_id(const httplib::Request& req, std::size_t index) {
  const std::string text = req.matches[static_cast<int>(index)];
  long long id = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), id);
  if (ec != std::errc{} || end != text.data() + text.size() || id <= 0) {
    throw HttpError(400, "invalid_id", "'" + excerpt(text, 40) + "' is not an id");
  }
  return id;
}

// The dashboard loads nothing but its own files (no inline script or style, no other origin),
// no other site may frame it (clickjacking Diagnose and Adopt), no answer is sniffed into
// another type, and no address of hem leaks to the sites a Help page links to.
httplib::Headers security_headers() {
  return {{"Content-Security-Policy", "default-src 'self'; frame-ancestors 'none'"},
          {"X-Frame-Options", "DENY"},
          {"X-Content-Type-Options", "nosniff"},
          {"Referrer-Policy", "no-referrer"}};
}

}  // namespace http

namespace {

std::string content_type_of(const std::filesystem::path& path) {
  const std::string ext = path.extension().string();
  if (ext == ".html") return "text/html; charset=utf-8";
  if (ext == ".js" || ext == ".mjs") return "text/javascript; charset=utf-8";
  if (ext == ".css") return "text/css; charset=utf-8";
  if (ext == ".svg") return "image/svg+xml";
  if (ext == ".json") return "application/json";
  if (ext == ".png") return "image/png";
  if (ext == ".ico") return "image/x-icon";
  return "application/octet-stream";
}

std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buffer;
}

// Text for one log line: control characters and the backslash as \xHH and \\, so that
// nothing a client sends can end the line or start another.
std::string loggable(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (c == '\\') {
      out.append("\\\\");
    } else if (byte < 0x20 || byte == 0x7f) {
      char escaped[5];
      std::snprintf(escaped, sizeof escaped, "\\x%02X", static_cast<unsigned>(byte));
      out.append(escaped);
    } else {
      out.push_back(c);
    }
  }
  return out;
}

// SQLite's primary result code for a locked database (the extended codes keep it in the low
// byte); spelled here so that this file needs no <sqlite3.h>.
constexpr int kSqliteBusy = 5;

// The API's error for a status httplib set itself (404 without a route, 400 on a request it
// cannot parse, 413, 414).
void send_status_error(const httplib::Request& req, httplib::Response& res) {
  const bool is_api = req.path.rfind("/api/", 0) == 0;
  const std::string path = excerpt(req.path, 120);
  switch (res.status) {
    case 404:
      http::send_error(res, 404, "not_found",
                       is_api ? "no endpoint " + req.method + " " + path : "no file " + path);
      break;
    case 413:
      http::send_error(res, 413, "payload_too_large", "the body is larger than the server accepts");
      break;
    case 414:
      http::send_error(res, 414, "uri_too_long", "the request's path and query are too long");
      break;
    default:
      http::send_error(res, res.status, "http_" + std::to_string(res.status),
                       "the request could not be served (HTTP " + std::to_string(res.status) + ")");
  }
}

}  // namespace

bool is_loopback_host(const std::string& host) {
  if (host == "localhost" || host == "::1") return true;
  in_addr address{};
  return inet_pton(AF_INET, host.c_str(), &address) == 1 && (ntohl(address.s_addr) >> 24) == 127;
}

http::ConnectionLimits connection_limits(const ServerOptions& o) {
  http::ConnectionLimits limits;
  limits.threads = o.threads;
  limits.head_timeout = std::chrono::seconds(o.head_timeout_s);
  limits.io_timeout = std::chrono::seconds(o.timeout_s);
  limits.max_connections_per_client = o.max_connections_per_client;
  limits.max_workers_per_client =
      o.max_workers_per_client > 0 ? o.max_workers_per_client : std::max(1, o.threads / 2);
  limits.transfer_grace = std::chrono::seconds(o.transfer_grace_s);
  limits.max_stalled_transfers = std::max(1, o.threads / 2);
  limits.min_transfer_bytes_per_s = o.min_transfer_bytes_per_s;
  limits.max_body_bytes = o.max_body_bytes;
  limits.body_budget_bytes = o.body_budget_bytes;
  return limits;
}

struct HttpServer::Impl {
  explicit Impl(ServerOptions o) : options(std::move(o)), http(connection_limits(options)) {}
  ServerOptions options;
  std::unique_ptr<http::ApiContext> api;
  http::ConnectionServer http;
  int port = 0;
  int listen_socket = -1;
  std::mutex log_mutex;

  // One line a request, flushed so that it shows at once. The line is made before the lock,
  // which covers one write: the workers queue on it for that alone. What the client sent is
  // loggable(): a path with %0A would otherwise write a line of its own choosing.
  void log_request(const httplib::Request& req, const httplib::Response& res) {
    if (options.log == nullptr) return;
    std::string line = utc_now();
    line.append(" ").append(loggable(req.remote_addr)).append(" ").append(loggable(req.method));
    line.append(" ").append(loggable(excerpt(req.path, 200))).append(" ");
    line.append(std::to_string(res.status)).append(" ");
    const std::string length = res.get_header_value("Content-Length");  // bodies from providers
    line.append(length.empty() ? std::to_string(res.body.size()) : length).append("\n");
    const std::lock_guard lock(log_mutex);
    options.log->write(line.data(), static_cast<std::streamsize>(line.size()));
    options.log->flush();
  }

  // A failure of the server's own, in full, for whoever runs it.
  void log_failure(const httplib::Request& req, std::string_view what) {
    if (options.log == nullptr) return;
    std::string line = utc_now() + " error " + loggable(req.method) + " " +
                       loggable(excerpt(req.path, 200)) + ": " + loggable(to_valid_utf8(what)) +
                       "\n";
    const std::lock_guard lock(log_mutex);
    options.log->write(line.data(), static_cast<std::streamsize>(line.size()));
    options.log->flush();
  }

  // Files below the web root only: the decoded path may not climb out (.., symlinks).
  void serve_static(const httplib::Request& req, httplib::Response& res) {
    // The ranges asked are put back only once the file is known and they fit it (httplib
    // applies them to whatever is answered, errors included).
    auto& request_ranges = const_cast<httplib::Request&>(req).ranges;
    httplib::Ranges ranges = std::exchange(request_ranges, {});
    std::string relative = req.path;
    if (relative.empty() || relative.back() == '/') relative += "index.html";
    if (relative.find('\0') != std::string::npos || relative.find("..") != std::string::npos) {
      http::send_error(res, 400, "bad_path", "the path may not contain '..'");
      return;
    }
    // Every file-system call takes an error code: a name too long or otherwise odd is a 404,
    // never an exception.
    std::error_code ec;
    const auto root = std::filesystem::canonical(options.web_root, ec);
    const auto file = std::filesystem::weakly_canonical(root / relative.substr(1), ec);
    const auto [root_end, file_it] =
        std::mismatch(root.begin(), root.end(), file.begin(), file.end());
    std::error_code type_ec;
    if (ec || root_end != root.end() || !std::filesystem::is_regular_file(file, type_ec)) {
      http::send_error(res, 404, "not_found", "no file " + req.path);
      return;
    }
    std::ifstream in(file, std::ios::binary);
    std::string body((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (auto refusal = http::fit_ranges(ranges, body.size())) {
      res.set_header("Content-Range", "bytes */" + std::to_string(body.size()));
      http::send_error(res, refusal->status, refusal->code, refusal->message);
      return;
    }
    request_ranges = std::move(ranges);
    res.set_content(std::move(body), content_type_of(file).c_str());
  }

  void configure() {
    http.set_default_headers(http::security_headers());
    http.set_payload_max_length(options.max_body_bytes);
    http.set_keep_alive_max_count(http.limits().max_requests_per_connection);
    http.set_tcp_nodelay(true);  // small JSON answers must not wait for delayed ACKs (40 ms)
    // Remembers the listening socket (httplib calls this for it alone) to widen its backlog.
    // SO_REUSEADDR only: httplib's default adds SO_REUSEPORT, with which a second `hem serve`
    // bound the same port and the kernel split the requests between the two.
    http.set_socket_options([this](socket_t sock) {
      int yes = 1;
      ::setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
      listen_socket = sock;
    });
    http.set_logger([this](const httplib::Request& req, const httplib::Response& res) {
      log_request(req, res);
    });
    http.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
      // Debian's httplib 0.11 compresses every text, JSON or SVG answer the client accepts
      // compressed, with Brotli at quality 11 when offered (browsers offer it): 66 ms of CPU
      // for a sample's FRF (61 kB), 5 ms for index.html (1 kB), against well under 1 ms to
      // send them as they are. hem serves loopback and a LAN, where those bytes cost less, so
      // the offer is withdrawn before httplib reads it. (httplib hands its own non-const
      // Request here as const.)
      auto& request = const_cast<httplib::Request&>(req);
      request.headers.erase("Accept-Encoding");
      // httplib would cut any answer to the ranges asked, error answers included, and build a
      // multipart answer of them in memory (1000 ranges of a 10 MB answer: 10 GB); it also
      // read past the end of a content provider's data for a range beyond it. Ranges are for
      // the static files (serve_static checks them): the API answers whole.
      if (req.path.rfind("/api/", 0) == 0) request.ranges.clear();
      if (auto refusal = http::check_request(req, options)) {
        request.ranges.clear();
        // The body, if any, is unread: it must not be taken for the next request.
        res.set_header("Connection", "close");
        http::ConnectionServer::close_after_this_request();
        http::send_error(res, refusal->status, refusal->code, refusal->message);
        return httplib::Server::HandlerResponse::Handled;
      }
      return httplib::Server::HandlerResponse::Unhandled;
    });
    // The server's own failures are logged in full and answered without their details (which
    // name SQL, files and internals).
    http.set_exception_handler(
        [this](const httplib::Request& req, httplib::Response& res, std::exception_ptr error) {
          try {
            std::rethrow_exception(error);
          } catch (const http::HttpError& e) {
            if (e.retry_after_s() > 0)
              res.set_header("Retry-After", std::to_string(e.retry_after_s()));
            http::send_error(res, e.status(), e.code(), e.what());
          } catch (const TooCostly& e) {
            http::send_error(res, 422, "too_costly", e.what());
          } catch (const InvalidInput& e) {
            http::send_error(res, 400, "invalid_input", e.what());
          } catch (const services::NotIdentifiable& e) {
            http::send_error(res, 422, "not_identifiable", e.what());
          } catch (const NumericalFailure& e) {
            // A method that cannot deliver for this input (no Q crossing, k' <= 0): the
            // request must change, the server did not fail.
            http::send_error(res, 422, "not_computable", e.what());
          } catch (const NotFound& e) {
            http::send_error(res, 404, "not_found", e.what());
          } catch (const db::DatabaseError& e) {
            log_failure(req, e.what());
            if ((e.sqlite_code() & 0xff) == kSqliteBusy) {
              res.set_header("Retry-After", "1");
              http::send_error(res, 503, "database_busy", "the database is busy; try again");
            } else {
              http::send_error(res, 500, "database",
                               "the database could not complete the request (see the server log)");
            }
          } catch (const std::exception& e) {
            log_failure(req, e.what());
            http::send_error(res, 500, "internal", "internal error (see the server log)");
          } catch (...) {
            log_failure(req, "unknown exception");
            http::send_error(res, 500, "internal", "internal error (see the server log)");
          }
        });
    // Statuses httplib sets itself (404 without a route, 413, 400 on bad requests) get the
    // API's error shape too.
    // Runs outside httplib's exception handling, on a worker: nothing may escape it (an
    // exception here ended the process: GET /api/x%FF put ill-formed UTF-8 into the message).
    http.set_error_handler([](const httplib::Request& req, httplib::Response& res) noexcept {
      if (!res.body.empty()) return;
      try {
        send_status_error(req, res);
      } catch (...) {
        res.set_content(R"({"error":{"code":"internal","message":"internal error"}})",
                        "application/json");
      }
    });

    http::ApiRoutes routes(http);
    routes.add(http::Method::get, "/api/health", {},
               {.summary = "liveness and version; while the demo data are made, how far",
                .success = "{status, version, seeding: {done, total} while the demo data are made}",
                .error_responses = false},
               [this](const httplib::Request&, httplib::Response& res) {
                 nlohmann::json health = {{"status", "ok"}, {"version", HEM_VERSION}};
                 // While the demo data are being made: how many samples are stored, of how many.
                 if (const auto seeding = api->seeding.running())
                   health["seeding"] = {{"done", seeding->done}, {"total", seeding->total}};
                 http::send_json(res, health);
               });
    http::register_model_routes(routes);
    http::register_effects_routes(routes);
    http::register_paper_routes(routes);
    http::register_docs_routes(routes, options.web_root);
    http::register_sample_routes(routes, *api);
    http::register_rig_routes(routes, *api);
    http::register_identify_routes(routes, *api);
    http::register_diagnose_routes(routes, *api);
    http::register_profile_routes(routes, *api);
    http::register_import_routes(routes, *api);
    http::register_openapi_route(routes);
    http.Get(R"(/(?!api/).*)", [this](const httplib::Request& req, httplib::Response& res) {
      serve_static(req, res);
    });
    http.Get("/", [this](const httplib::Request& req, httplib::Response& res) {
      serve_static(req, res);
    });
  }
};

namespace {

// Whether `inner` is `outer` or lies below it, once both are resolved (links, "..").
bool lies_within(const std::filesystem::path& inner, const std::filesystem::path& outer) {
  std::error_code ec;
  const auto a = std::filesystem::weakly_canonical(std::filesystem::absolute(inner, ec), ec);
  const auto b = std::filesystem::weakly_canonical(std::filesystem::absolute(outer, ec), ec);
  if (ec) return false;
  const auto [b_end, a_it] = std::mismatch(b.begin(), b.end(), a.begin(), a.end());
  return b_end == b.end();
}

}  // namespace

HttpServer::HttpServer(ServerOptions options) : impl_(std::make_unique<Impl>(std::move(options))) {
  auto& o = impl_->options;
  if (!is_loopback_host(o.host) && !o.api_token) {
    throw InvalidInput("listening on " + o.host +
                       " (not loopback) needs a token: set HEM_API_TOKEN");
  }
  if (o.api_token && o.api_token->empty()) throw InvalidInput("HEM_API_TOKEN is empty");
  if (!std::filesystem::is_directory(o.web_root)) {
    throw InvalidInput("web folder " + o.web_root.string() + " does not exist (--web)");
  }
  if (o.threads < 1 || o.threads > 256) throw InvalidInput("threads must be from 1 to 256");
  if (o.timeout_s < 1 || o.head_timeout_s < 1) throw InvalidInput("timeouts must be >= 1 s");
  if (o.max_connections_per_client < 1) {
    throw InvalidInput("max_connections_per_client must be >= 1");
  }
  if (o.max_workers_per_client < 0 || o.max_workers_per_client > o.threads) {
    throw InvalidInput("max_workers_per_client must be from 0 (half the threads) to threads");
  }
  if (o.body_budget_bytes < o.max_body_bytes) {
    throw InvalidInput("the body budget must hold at least one body of the largest size");
  }
  if (o.transfer_grace_s < 1 || o.min_transfer_bytes_per_s < 1) {
    throw InvalidInput("the transfer grace must be >= 1 s and the minimum rate >= 1 byte/s");
  }
  // The static handler serves every file below the web folder: the database (and its -wal
  // and -shm files) must not be one of them.
  if (lies_within(o.database, o.web_root)) {
    throw InvalidInput("the database " + o.database.string() + " lies inside the served folder " +
                       o.web_root.string() +
                       ", where anyone could download it: choose another --db");
  }
  if (o.database.has_parent_path()) std::filesystem::create_directories(o.database.parent_path());
  // The computing threads (the pool's workers, the job worker) yield to the request threads:
  // GET /api/health answers at once while a diagnosis holds every core.
  set_compute_nice(http::kComputeNice);
  impl_->api = std::make_unique<http::ApiContext>(o.database);
  // The demo data in the background: the server answers while they are made (health says how
  // far), and a restart on a seeded file makes none.
  if (o.seed_demo_data && http::needs_demo_data(*impl_->api)) {
    http::ApiContext& api = *impl_->api;
    api.seeding.start(
        [&api, log = o.log](const std::atomic<bool>& stop,
                            const http::BackgroundSeeding::Progress& progress) {
          http::seed_demo_data(api, log, stop, progress);
        },
        o.log);
  }
  impl_->configure();
  if (o.port == 0) {
    impl_->port = impl_->http.bind_to_any_port(o.host);
    if (impl_->port <= 0) throw Error("cannot bind any port on " + o.host);
  } else {
    if (!impl_->http.bind_to_port(o.host, o.port)) {
      throw Error("cannot listen on " + o.host + ":" + std::to_string(o.port) +
                  " (in use, or not an address of this machine)");
    }
    impl_->port = o.port;
  }
  // Debian's httplib 0.11 listens with a backlog of 5: more clients connecting at once than that
  // overflow the accept queue, and the kernel drops their handshakes, which the clients repeat
  // only after a second (one second of wrk with 32 connections overflowed it 45 times; the old
  // benchmark's p99 of GET frf was 1.0 s). listen() again on the bound socket sets the backlog
  // to the system's maximum.
  if (impl_->listen_socket >= 0) ::listen(impl_->listen_socket, SOMAXCONN);
}

HttpServer::~HttpServer() {
  stop();
}

int HttpServer::port() const {
  return impl_->port;
}

void HttpServer::run() {
  impl_->http.listen_after_bind();
}

void HttpServer::stop() {
  if (impl_ && impl_->http.is_running()) impl_->http.stop();
}

}  // namespace hem::server
