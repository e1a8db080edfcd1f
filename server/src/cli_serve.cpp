// `hem serve`: the dashboard and REST API until SIGINT or SIGTERM.

#include <pthread.h>
#include <sys/stat.h>
#include <unistd.h>
#include <array>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <thread>

#include "hem/support/error.hpp"
#include "hem_db/error.hpp"
#include "hem_server/cli.hpp"
#include "hem_server/cli_args.hpp"
#include "hem_server/http_server.hpp"

namespace hem::server {
namespace {

constexpr std::array<OptionSpec, 10> kServeOptions{{
    {"port", true, "TCP port (default 8080; 0 picks a free one and prints it)"},
    {"host", true, "address to listen on (default 127.0.0.1; others need HEM_API_TOKEN)"},
    {"db", true, "SQLite file (default data/hem.sqlite, created with demo data)"},
    {"web", true,
     "folder of the dashboard's static files (default <hem's folder>/../share/hem/web where "
     "that exists, as where hem is installed, else the project's web/)"},
    {"threads", true, "worker threads: requests served at once (default 64)"},
    {"max-body-mb", true, "largest request body in MiB (default 64)"},
    {"body-budget-mb", true,
     "request bodies read at once, in MiB over all connections (default 128; at least "
     "--max-body-mb)"},
    {"no-demo", false, "do not seed demo data into an empty database"},
    {"allowed-host", true,
     "names the Host header may give besides loopback and --host, comma-separated"},
    {"help", false, "this text"},
}};

constexpr std::string_view kServeUsage =
    "usage: hem serve [--port N] [--host ADDR] [--db PATH] [--web DIR] [--allowed-host NAMES]\n"
    "Serves the dashboard, its Help (docs/ beside the web folder) and the REST API\n"
    "(docs/api.md). Writes need\n"
    "Authorization: Bearer $HEM_API_TOKEN when the token is set, and it must be set to listen\n"
    "on any address other than loopback.\n"
    "Limits (README: \"What hem overrides in httplib and why\"): a body is read only while the\n"
    "bodies being read fit in the body budget, 128 MiB by default (else 503 with Retry-After at\n"
    "once; a CSV upload is held about 6 times its size while parsed); a body or an answer\n"
    "slower than 32 KiB/s after 10 s is dropped, and one that stalls for 1 s while half the\n"
    "workers wait on stalled peers; one client address holds at most half the worker\n"
    "threads; a Range is served on static files only, at most 8 ranges and no more bytes\n"
    "than the file; a body on GET, HEAD or DELETE is a 400, and the connection closes after any\n"
    "refused request.\n";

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

// An installed hem (the container's) finds its dashboard beside itself; a build tree's hem falls
// back to the source tree it was built from, which is all that a compile-time path can name.
std::filesystem::path default_web_root() {
  std::error_code ec;
  const auto binary = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const auto installed = binary.parent_path().parent_path() / "share" / "hem" / "web";
    if (std::filesystem::is_directory(installed, ec)) return installed;
  }
  return HEM_DEFAULT_WEB_DIR;
}

// SQLite's own "unable to open database file" names no cause. The usual one in a container is a
// bind-mounted folder owned by root while hem runs as an unprivileged user: say so.
void require_writable_database(const std::filesystem::path& database) {
  std::error_code ec;
  // The first folder that exists up the path is where hem must create the rest.
  auto folder = std::filesystem::absolute(database, ec).parent_path();
  while (!std::filesystem::exists(folder, ec) && folder != folder.root_path())
    folder = folder.parent_path();
  const bool file_exists = std::filesystem::exists(database, ec);
  const auto& target = file_exists ? database : folder;
  // A database in WAL mode also writes its -wal and -shm files beside it: the folder must be
  // writable even when the file is.
  if (::access(folder.c_str(), W_OK | X_OK) == 0 &&
      (!file_exists || ::access(database.c_str(), R_OK | W_OK) == 0)) {
    return;
  }
  struct stat info {};
  const bool known = ::stat(target.c_str(), &info) == 0;
  throw InvalidInput(
      "cannot write the database " + database.string() + ": " + target.string() +
      (known ? " belongs to uid " + std::to_string(info.st_uid) : std::string(" is not writable")) +
      " and hem runs as uid " + std::to_string(::getuid()) + ". Give it to that user (chown " +
      std::to_string(::getuid()) + " " + target.string() +
      "), use a named volume, or choose another --db");
}

// A database hem cannot use (corrupt, another program's, of a newer schema) is the caller's
// choice of --db, not a failure of hem's: exit 2 with the reason, as for any bad input.
HttpServer open_server(const ServerOptions& options) {
  try {
    return HttpServer(options);
  } catch (const db::DatabaseError& e) {
    const std::string path = options.database.string(), what = e.what();
    // Most messages name the file already; SQLite's own ("file is not a database") do not.
    if (what.find(path) != std::string::npos) throw InvalidInput(what);
    throw InvalidInput("cannot use the database " + path + ": " + what);
  }
}

}  // namespace

int serve_command(std::span<const std::string> raw, std::ostream& out, std::ostream& err) {
  const Arguments args(raw, kServeOptions);
  if (args.has("help")) {
    out << kServeUsage << options_help(kServeOptions);
    return kExitOk;
  }
  ServerOptions options;
  options.port = whole_number(args, "port", 8080, 0, 65535);
  options.host = args.value("host").value_or("127.0.0.1");
  options.database = args.value("db").value_or("data/hem.sqlite");
  options.web_root = args.value("web").value_or(default_web_root().string());
  options.threads = whole_number(args, "threads", ServerOptions{}.threads, 1, 256);
  options.max_body_bytes = static_cast<std::size_t>(whole_number(args, "max-body-mb", 64, 1, 4096))
                           << 20;
  options.body_budget_bytes =
      static_cast<std::size_t>(whole_number(args, "body-budget-mb", 128, 1, 65536)) << 20;
  if (options.body_budget_bytes < options.max_body_bytes) {
    throw InvalidInput("--body-budget-mb must be at least --max-body-mb");
  }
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
  require_writable_database(options.database);
  options.log = &out;

  // SIGINT and SIGTERM are taken by a thread that stops the server, not by a handler.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  HttpServer server = open_server(options);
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
