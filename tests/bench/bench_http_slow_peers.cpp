// GET /api/health while the server is under a slow-peer attack (issue #29): 70 clients of one
// address each ask for an 8 MiB static file and read nothing (before, they held all 64 workers
// and 8 of 10 health probes timed out over 90 s), while another client asks for the same file in
// two ranges (a 2 MiB multipart answer) over and over. The baseline is the same probe on the
// idle server in the same run. Target: p99 <= 50 ms with the attack.
//
// Each benchmark is one window of 400 probes, one every 5 ms on a keep-alive connection;
// reported: p50, p99, max (ms).

#include <arpa/inet.h>
#include <httplib.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <benchmark/benchmark.h>

#include "hem_server/http_server.hpp"

namespace {

using Clock = std::chrono::steady_clock;

constexpr int kSlowPeers = 70;
constexpr int kProbes = 400;
constexpr std::size_t kFileBytes = std::size_t{8} << 20;
constexpr double kTargetP99Ms = 50;

bool g_failed = false;

struct Latency {
  int probes = 0;
  double p50_ms = 0;
  double p99_ms = 0;
  double max_ms = 0;
};
Latency g_idle;
Latency g_attacked;

// A server on a scratch folder with big.bin in its web root, for the whole program.
class Server {
 public:
  Server() {
    dir_ =
        std::filesystem::temp_directory_path() / ("hem-bench-slow-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_ / "web");
    std::ofstream(dir_ / "web" / "big.bin", std::ios::binary) << std::string(kFileBytes, 'b');
    hem::server::ServerOptions o;
    o.port = 0;
    o.database = dir_ / "hem.sqlite";
    o.web_root = dir_ / "web";
    o.seed_demo_data = false;
    server_ = std::make_unique<hem::server::HttpServer>(o);
    thread_ = std::thread([this] { server_->run(); });
    httplib::Client c("127.0.0.1", port());
    for (int i = 0; i < 500 && !c.Get("/api/health"); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ~Server() {
    server_->stop();
    thread_.join();
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;
  int port() const { return server_->port(); }

 private:
  std::filesystem::path dir_;
  std::unique_ptr<hem::server::HttpServer> server_;
  std::thread thread_;
};

Server& server() {
  static Server instance;
  return instance;
}

// A connection from `source` that asks for big.bin and reads nothing (a 4 KiB receive buffer:
// the server's writes stall at once).
class SlowReader {
 public:
  SlowReader(int port, const char* source) : fd_(::socket(AF_INET, SOCK_STREAM, 0)) {
    const int small = 4096;
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &small, sizeof small);
    sockaddr_in from{};
    from.sin_family = AF_INET;
    ::inet_pton(AF_INET, source, &from.sin_addr);
    ::bind(fd_, reinterpret_cast<sockaddr*>(&from), sizeof from);
    sockaddr_in to{};
    to.sin_family = AF_INET;
    to.sin_port = htons(static_cast<std::uint16_t>(port));
    ::inet_pton(AF_INET, "127.0.0.1", &to.sin_addr);
    if (::connect(fd_, reinterpret_cast<sockaddr*>(&to), sizeof to) == 0) {
      const std::string request = "GET /big.bin HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n";
      ok_ = ::send(fd_, request.data(), request.size(), MSG_NOSIGNAL) ==
            static_cast<ssize_t>(request.size());
    }
  }
  ~SlowReader() { ::close(fd_); }
  SlowReader(const SlowReader&) = delete;
  SlowReader& operator=(const SlowReader&) = delete;
  bool ok() const { return ok_; }

 private:
  int fd_;
  bool ok_ = false;
};

std::optional<Latency> probe_health() {
  httplib::Client c("127.0.0.1", server().port());
  c.set_keep_alive(true);
  c.set_read_timeout(30, 0);
  std::vector<double> ms;
  for (int i = 0; i < kProbes; ++i) {
    const auto start = Clock::now();
    const auto r = c.Get("/api/health");
    if (!r || r->status != 200) return std::nullopt;
    ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - start).count());
    std::this_thread::sleep_until(start + std::chrono::milliseconds(5));
  }
  std::sort(ms.begin(), ms.end());
  return Latency{kProbes, ms[ms.size() / 2], ms[ms.size() * 99 / 100], ms.back()};
}

void report(benchmark::State& state, const Latency& latency) {
  state.SetIterationTime(latency.probes * 1e-3 * latency.p50_ms);
  state.SetItemsProcessed(latency.probes);
  state.counters["p50_ms"] = latency.p50_ms;
  state.counters["p99_ms"] = latency.p99_ms;
  state.counters["max_ms"] = latency.max_ms;
}

void BM_HealthIdle(benchmark::State& state) {
  for (auto _ : state) {
    const auto latency = probe_health();
    if (!latency) {
      state.SkipWithError("GET /api/health failed on the idle server");
      g_failed = true;
      break;
    }
    g_idle = *latency;
    report(state, *latency);
  }
}

void BM_HealthWith70SlowPeersAndARange(benchmark::State& state) {
  for (auto _ : state) {
    std::vector<std::unique_ptr<SlowReader>> peers;
    for (int i = 0; i < kSlowPeers; ++i)
      peers.push_back(std::make_unique<SlowReader>(server().port(), "127.0.0.2"));
    std::atomic<bool> done{false};
    std::atomic<int> ranged{0};
    std::thread ranges([&] {
      httplib::Client c("127.0.0.1", server().port());
      c.set_keep_alive(true);
      const httplib::Headers two_ranges{{"Range", "bytes=0-1048575,4194304-5242879"}};
      while (!done) {
        if (const auto r = c.Get("/big.bin", two_ranges); r && r->status == 206) ++ranged;
      }
    });
    std::this_thread::sleep_for(std::chrono::milliseconds(300));  // the peers reach workers
    const auto latency = probe_health();
    done = true;
    ranges.join();
    const bool peers_ok =
        std::all_of(peers.begin(), peers.end(), [](const auto& p) { return p->ok(); });
    if (!latency || !peers_ok || ranged == 0) {
      state.SkipWithError("a probe failed, a slow peer could not connect, or no range was served");
      g_failed = true;
      break;
    }
    g_attacked = *latency;
    report(state, *latency);
    state.counters["range_answers"] = ranged.load();
  }
}

BENCHMARK(BM_HealthIdle)->Iterations(1)->UseManualTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_HealthWith70SlowPeersAndARange)
    ->Iterations(1)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  if (g_idle.probes > 0 && g_attacked.probes > 0) {
    std::printf(
        "\nGET /api/health p99 with %d slow readers and a range request vs idle (same run): "
        "%.2f ms vs %.2f ms (p50 %.2f vs %.2f, max %.2f vs %.2f); target <= %.0f ms: %s\n",
        kSlowPeers, g_attacked.p99_ms, g_idle.p99_ms, g_attacked.p50_ms, g_idle.p50_ms,
        g_attacked.max_ms, g_idle.max_ms, kTargetP99Ms,
        g_attacked.p99_ms <= kTargetP99Ms ? "met" : "MISSED");
  }
  benchmark::Shutdown();
  return g_failed ? 1 : 0;
}
