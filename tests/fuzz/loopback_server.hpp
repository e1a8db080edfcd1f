#pragma once
// A real hem::server::HttpServer for the REST fuzz targets: on 127.0.0.1, a free port, its own
// temporary folder (SQLite file, a one-file web root), served by a thread for the life of the
// process. Targets make one with `new` and never delete it: libFuzzer ends the process with
// exit(), and tearing the server down from a static destructor would race its workers.

#include <filesystem>
#include <memory>
#include <thread>

#include "hem_server/http_server.hpp"

namespace hem::fuzz {

class LoopbackServer {
 public:
  LoopbackServer();
  LoopbackServer(const LoopbackServer&) = delete;
  LoopbackServer& operator=(const LoopbackServer&) = delete;

  [[nodiscard]] int port() const { return server_->port(); }

 private:
  std::filesystem::path folder_;
  std::unique_ptr<server::HttpServer> server_;
  std::thread thread_;
};

}  // namespace hem::fuzz
