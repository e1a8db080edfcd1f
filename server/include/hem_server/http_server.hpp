#pragma once
// `hem serve`: the REST API of docs/api.md and the static dashboard, over
// cpp-httplib. Handlers are thin: parse, call the same core functions as the command line,
// serialise. One error shape for the whole API: {"error": {"code", "message"}}.
//
// Eigen stays out of this header (Debian's httplib.h defines the macro _res that Eigen uses).

#include <cstddef>
#include <filesystem>
#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace hem::server {

struct ServerOptions {
  // Address to listen on. Loopback needs no token; any other address requires api_token for
  // every write and refuses to start without one.
  std::string host = "127.0.0.1";
  int port = 8080;  // 0: any free port (see HttpServer::port())
  // The SQLite file; created with its folder if missing.
  std::filesystem::path database = "data/hem.sqlite";
  // Static files of the dashboard; requests never leave this folder.
  std::filesystem::path web_root = "web";
  // Bearer token for writes (HEM_API_TOKEN); required off loopback.
  std::optional<std::string> api_token;
  // Names the Host header may give besides the loopback names and `host` itself (a web page
  // elsewhere that resolves its own name to 127.0.0.1 must not reach the API: DNS rebinding).
  // Listening on a wildcard address (0.0.0.0, ::) with none given accepts any name.
  std::vector<std::string> allowed_hosts;
  // Request bodies above this many bytes are refused with 413.
  std::size_t max_body_bytes = std::size_t{64} << 20;
  // The bytes of request bodies read at once, over all connections (each is held whole while
  // it is parsed): a body that does not fit beside those being read is refused at once with
  // 503 and Retry-After. At least max_body_bytes.
  std::size_t body_budget_bytes = std::size_t{128} << 20;
  // Worker threads serving requests (a bounded pool). A worker is busy only while a request is
  // read, served or written; idle and slow connections wait in one poller thread
  // (connection_server.hpp), so this bounds the requests in progress, not the connections.
  int threads = 64;
  // Each read of a body and each write of an answer must progress within this many seconds.
  int timeout_s = 30;
  // A request's line and headers must arrive within this many seconds of their first byte.
  int head_timeout_s = 10;
  // Open connections one client address may hold (503 beyond).
  int max_connections_per_client = 128;
  // Workers one client address may hold at once (0: half of `threads`); its other ready
  // connections wait for one of them, so that other clients are always served.
  int max_workers_per_client = 0;
  // A body must arrive, and an answer be read, at min_transfer_bytes_per_s on average from
  // transfer_grace_s after it began; a slower peer is dropped.
  int transfer_grace_s = 10;
  std::size_t min_transfer_bytes_per_s = 32 * 1024;
  // On first start with an empty database, store demo samples made by the virtual rig.
  bool seed_demo_data = true;
  // Where one line per request is logged (nullptr: nowhere).
  std::ostream* log = nullptr;
};

class HttpServer {
 public:
  // Opens (and migrates) the database, seeds demo data if asked and empty, registers routes,
  // binds the port. Throws InvalidInput for options that cannot work (no token off loopback,
  // missing web folder, a database inside the web folder), Error if the port cannot be bound
  // (another server on it included).
  explicit HttpServer(ServerOptions options);
  ~HttpServer();
  HttpServer(const HttpServer&) = delete;
  HttpServer& operator=(const HttpServer&) = delete;

  int port() const;
  // Serves until stop() (from another thread or a signal handler).
  void run();
  void stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

bool is_loopback_host(const std::string& host);

}  // namespace hem::server
