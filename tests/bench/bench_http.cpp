// The REST API under load on loopback: 32 concurrent connections reading a sample's FRF points
// (JSON) and rendering one plot (SVG), against the server's bare overhead (GET /api/health) in
// the same run. Reports requests per second and the 99th percentile latency.

#include <httplib.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <thread>
#include <vector>

#include "bench_compare.hpp"
#include "hem_server/http_server.hpp"

namespace {

constexpr int kConnections = 32;
constexpr int kRequestsPerConnection = 50;

class Server {
 public:
  Server() {
    hem::server::ServerOptions o;
    o.port = 0;
    o.database = std::filesystem::temp_directory_path() / "hem-bench-http.sqlite";
    std::filesystem::remove(o.database);
    o.web_root = HEM_BENCH_WEB_DIR;
    o.seed_demo_data = false;
    o.threads = kConnections;
    server_ = std::make_unique<hem::server::HttpServer>(o);
    thread_ = std::thread([this] { server_->run(); });
    httplib::Client c("127.0.0.1", server_->port());
    while (!c.Get("/api/health"))
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    // One sample with the paper's Table 3 run (174 dwells) from the rig.
    c.Post("/api/rig", R"({"preset": "sample1", "seed": 1})", "application/json");
  }
  ~Server() {
    server_->stop();
    thread_.join();
  }
  int port() const { return server_->port(); }

 private:
  std::unique_ptr<hem::server::HttpServer> server_;
  std::thread thread_;
};

Server& server() {
  static Server instance;
  return instance;
}

void load(benchmark::State& state, const std::string& path) {
  const int port = server().port();
  std::vector<double> latencies_ms;
  std::int64_t requests = 0;
  for (auto _ : state) {
    std::vector<std::vector<double>> per_thread(kConnections);
    std::vector<std::thread> clients;
    for (int t = 0; t < kConnections; ++t) {
      clients.emplace_back([&, t] {
        httplib::Client c("127.0.0.1", port);
        c.set_keep_alive(true);
        c.set_tcp_nodelay(true);
        for (int i = 0; i < kRequestsPerConnection; ++i) {
          const auto start = std::chrono::steady_clock::now();
          const auto r = c.Get(path);
          const auto end = std::chrono::steady_clock::now();
          if (!r || r->status != 200) continue;
          per_thread[t].push_back(std::chrono::duration<double, std::milli>(end - start).count());
        }
      });
    }
    for (auto& c : clients)
      c.join();
    for (const auto& v : per_thread)
      latencies_ms.insert(latencies_ms.end(), v.begin(), v.end());
    requests += kConnections * kRequestsPerConnection;
  }
  std::sort(latencies_ms.begin(), latencies_ms.end());
  const auto at = [&](double q) {
    return latencies_ms.empty()
               ? 0.0
               : latencies_ms[static_cast<std::size_t>(q * (latencies_ms.size() - 1))];
  };
  state.SetItemsProcessed(requests);
  state.counters["p50_ms"] = at(0.50);
  state.counters["p99_ms"] = at(0.99);
  state.counters["ok"] = static_cast<double>(latencies_ms.size());
}

void BM_Health(benchmark::State& state) {
  load(state, "/api/health");
}
void BM_FrfJson(benchmark::State& state) {
  load(state, "/api/samples/1/frf");
}
void BM_PlotSvg(benchmark::State& state) {
  load(state, "/api/samples/1/plots/K.svg");
}
BENCHMARK(BM_Health)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FrfJson)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PlotSvg)->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  return hem::bench::run_with_comparisons(
      argc, argv,
      {{"BM_FrfJson", "BM_Health", "GET frf (174 points, JSON) vs GET health, 32 connections"},
       {"BM_PlotSvg", "BM_Health",
        "GET plot (SVG with fixed points) vs GET health, 32 connections"}});
}
