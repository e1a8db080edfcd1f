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
  // Request bodies above this many bytes are refused with 413.
  std::size_t max_body_bytes = std::size_t{64} << 20;
  // Worker threads serving requests (a bounded pool). httplib 0.11 serves a connection on one
  // worker for its whole life, an idle keep-alive one too (up to 5 s after its last request),
  // so this bounds the connections served at once: with 8, a ninth client waited 5 s behind
  // eight idle browser connections. An idle worker costs a stack, no CPU.
  int threads = 64;
  // Socket read and write timeouts, seconds.
  int timeout_s = 30;
  // On first start with an empty database, store demo samples made by the virtual rig.
  bool seed_demo_data = true;
  // Where one line per request is logged (nullptr: nowhere).
  std::ostream* log = nullptr;
};

class HttpServer {
 public:
  // Opens (and migrates) the database, seeds demo data if asked and empty, registers routes,
  // binds the port. Throws InvalidInput for options that cannot work (no token off loopback,
  // missing web folder), Error if the port cannot be bound.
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
