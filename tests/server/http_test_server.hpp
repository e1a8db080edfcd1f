#pragma once
// A real `hem serve` on loopback for the HTTP tests: started on a free port in a thread,
// stopped and joined when the guard goes (cpp-httplib's own tests do the same).

#include <httplib.h>

#include <chrono>
#include <thread>

#include "hem_server/http_server.hpp"
#include "hem_test.hpp"

namespace hem::test {

class TestServer {
 public:
  explicit TestServer(server::ServerOptions options) : server_(with_defaults(std::move(options))) {
    thread_ = std::thread([this] { server_.run(); });
    // Wait until it answers; a server that never does fails the test here, not later.
    for (int i = 0; i < 500; ++i) {
      if (client().Get("/api/health")) return;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    server_.stop();
    thread_.join();
    throw std::runtime_error("the test server did not answer GET /api/health within 5 s");
  }
  ~TestServer() {
    server_.stop();
    thread_.join();
  }
  TestServer(const TestServer&) = delete;
  TestServer& operator=(const TestServer&) = delete;

  int port() const { return server_.port(); }
  httplib::Client client() const {
    httplib::Client c("127.0.0.1", port());
    c.set_read_timeout(60, 0);
    return c;
  }

  static server::ServerOptions with_defaults(server::ServerOptions o) {
    o.port = 0;
    if (o.web_root == "web") o.web_root = std::filesystem::path(HEM_SOURCE_DIR) / "web";
    return o;
  }

 private:
  server::HttpServer server_;
  std::thread thread_;
};

// A server on `database` without demo data: what the API tests start from.
inline server::ServerOptions options_at(const std::filesystem::path& database) {
  server::ServerOptions o;
  o.database = database;
  o.seed_demo_data = false;
  return o;
}

// options_at on the test's scratch directory's hem.sqlite.
inline server::ServerOptions scratch_options() {
  return options_at(scratch_dir() / "hem.sqlite");
}

inline nlohmann::json json_of(const httplib::Result& r) {
  if (!r) throw std::runtime_error("no response");
  return nlohmann::json::parse(r->body);
}

// Waits until GET /api/health no longer reports the demo data being made (a guard of 10 min
// against a server that never finishes, not a measure of time).
inline void wait_for_demo_data(const TestServer& server) {
  for (int i = 0; i < 6000; ++i) {
    if (!json_of(server.client().Get("/api/health")).contains("seeding")) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  throw std::runtime_error("the demo data were still being made after 10 minutes");
}

}  // namespace hem::test
