// `hem serve`: the dashboard and REST API until SIGINT or SIGTERM.

#include <pthread.h>
#include <array>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <iostream>
#include <thread>

#include "hem/error.hpp"
#include "hem_server/cli.hpp"
#include "hem_server/cli_args.hpp"
#include "hem_server/http_server.hpp"

namespace hem::server {
namespace {

constexpr std::array<OptionSpec, 9> kOptions{{
    {"port", true, "TCP port (default 8080; 0 picks a free one and prints it)"},
    {"host", true, "address to listen on (default 127.0.0.1; others need HEM_API_TOKEN)"},
    {"db", true, "SQLite file (default data/hem.sqlite, created with demo data)"},
    {"web", true, "folder of the dashboard's static files (default the project's web/)"},
    {"threads", true, "worker threads: connections served at once (default 64)"},
    {"max-body-mb", true, "largest request body in MiB (default 64)"},
    {"no-demo", false, "do not seed demo data into an empty database"},
    {"allowed-host", true,
     "names the Host header may give besides loopback and --host, comma-separated"},
    {"help", false, "this text"},
}};

constexpr std::string_view kUsage =
    "usage: hem serve [--port N] [--host ADDR] [--db PATH] [--web DIR] [--allowed-host NAMES]\n"
    "Serves the dashboard and the REST API (interfaces.md section 4). Writes need\n"
    "Authorization: Bearer $HEM_API_TOKEN when the token is set, and it must be set to listen\n"
    "on any address other than loopback.\n";

int whole_number(const Arguments& args, std::string_view name, int fallback, int lo, int hi) {
  const auto text = args.value(name);
  if (!text) return fallback;
  const double v = parse_number(*text, "--" + std::string(name));
  if (v < lo || v > hi || v != std::floor(v)) {
    throw InvalidInput("--" + std::string(name) + " must be a whole number from " +
                       std::to_string(lo) + " to " + std::to_string(hi));
  }
  return static_cast<int>(v);
}

}  // namespace

int serve_command(std::span<const std::string> raw, std::ostream& out, std::ostream& err) {
  const Arguments args(raw, kOptions);
  if (args.has("help")) {
    out << kUsage << options_help(kOptions);
    return kExitOk;
  }
  ServerOptions options;
  options.port = whole_number(args, "port", 8080, 0, 65535);
  options.host = args.value("host").value_or("127.0.0.1");
  options.database = args.value("db").value_or("data/hem.sqlite");
  options.web_root = args.value("web").value_or(HEM_DEFAULT_WEB_DIR);
  options.threads = whole_number(args, "threads", ServerOptions{}.threads, 1, 256);
  options.max_body_bytes = static_cast<std::size_t>(whole_number(args, "max-body-mb", 64, 1, 4096))
                           << 20;
  options.seed_demo_data = !args.has("no-demo");
  if (const auto hosts = args.value("allowed-host")) {
    std::string_view rest = *hosts;
    while (!rest.empty()) {
      const auto comma = rest.find(',');
      const auto name = rest.substr(0, comma);
      if (!name.empty()) options.allowed_hosts.emplace_back(name);
      rest = comma == std::string_view::npos ? std::string_view{} : rest.substr(comma + 1);
    }
  }
  if (const char* token = std::getenv("HEM_API_TOKEN")) options.api_token = token;
  options.log = &out;

  // SIGINT and SIGTERM are taken by a thread that stops the server, not by a handler.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  HttpServer server(options);
  err << "hem serve: listening on http://" << options.host << ':' << server.port() << "/ (db "
      << options.database.string() << ")\n"
      << std::flush;
  std::thread stopper([&] {
    int signal = 0;
    sigwait(&signals, &signal);
    server.stop();
  });
  server.run();
  pthread_kill(stopper.native_handle(), SIGTERM);  // wakes the waiter if run() ended otherwise
  stopper.join();
  err << "hem serve: stopped\n";
  return kExitOk;
}

}  // namespace hem::server
