#include "loopback_server.hpp"

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <string>

#include "fuzz_check.hpp"
#include "raw_http.hpp"

namespace hem::fuzz {
namespace {

std::filesystem::path make_folder() {
  std::string pattern = (std::filesystem::temp_directory_path() / "hem-fuzz-XXXXXX").string();
  if (::mkdtemp(pattern.data()) == nullptr) violated("cannot make a temporary folder");
  return pattern;
}

}  // namespace

LoopbackServer::LoopbackServer() : folder_(make_folder()) {
  std::filesystem::create_directory(folder_ / "web");
  std::ofstream(folder_ / "web" / "index.html") << "<!doctype html><title>hem</title>\n";
  server::ServerOptions options;
  options.host = "127.0.0.1";
  options.port = 0;
  options.database = folder_ / "hem.sqlite";
  options.web_root = folder_ / "web";
  options.seed_demo_data = false;
  // Few workers: one request at a time comes, and each thread costs ASan a large stack.
  options.threads = 4;
  options.timeout_s = 10;
  server_ = std::make_unique<server::HttpServer>(options);
  thread_ = std::thread([this] { server_->run(); });
  thread_.detach();
  // Until it answers: run() starts serving a moment after the thread does.
  for (int attempt = 0;; ++attempt) {
    if (exchange(port(), http_request("GET", "/api/health"), 1).status == 200) break;
    if (attempt == 500) violated("the server did not answer GET /api/health within 5 s");
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  // The folder goes at exit; the server's open files go with the process.
  static const std::filesystem::path folder = folder_;
  std::atexit([] {
    std::error_code ignored;
    std::filesystem::remove_all(folder, ignored);
  });
}

}  // namespace hem::fuzz
