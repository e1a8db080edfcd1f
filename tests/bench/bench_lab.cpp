// A lab's years in one store: the reads of the dashboard and of a script on a database of 10^5
// samples and 10^4 runs (lab_database.hpp), each against the same read on the demo database
// (18 samples) in the same run. The target is each at most twice the demo's time (a ratio of
// at least 0.5 below), and the home page interactive in Chromium within 1 s.
//
// Over HTTP (a real `hem serve` on loopback, one keep-alive client): the home page's list (the
// first page, newest change first), a name search, a sample's page, its FRF points and its
// plot (the last two from the server's response cache after the first request, as the
// dashboard gets them). In the store, without the cache: the first page and a sample's FRF
// points. HEM_BENCH_LAB_SAMPLES and HEM_BENCH_LAB_RUNS change the size (default 100000, 10000);
// the databases are kept in build/release/bench-data and reused.

#include <httplib.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <thread>

#include "bench_compare.hpp"
#include "hem_server/http_server.hpp"
#include "lab_database.hpp"

extern char** environ;

namespace {

namespace fs = std::filesystem;

std::int64_t size_from_env(const char* name, std::int64_t fallback) {
  const char* text = std::getenv(name);
  return text != nullptr && std::atoll(text) > 0 ? std::atoll(text) : fallback;
}

hem::bench::LabSize lab_size() {
  return {size_from_env("HEM_BENCH_LAB_SAMPLES", 100'000),
          size_from_env("HEM_BENCH_LAB_RUNS", 10'000)};
}

// A server on a database until the program ends.
class Server {
 public:
  Server(const fs::path& database, bool seed) {
    hem::server::ServerOptions o;
    o.port = 0;
    o.database = database;
    o.web_root = HEM_BENCH_WEB_DIR;
    o.seed_demo_data = seed;
    server_ = std::make_unique<hem::server::HttpServer>(o);
    thread_ = std::thread([this] { server_->run(); });
    httplib::Client c("127.0.0.1", server_->port());
    while (!c.Get("/api/health"))
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ~Server() {
    server_->stop();
    thread_.join();
  }
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;
  int port() const { return server_->port(); }
  // The demo data are made in the background: until health no longer reports them.
  void wait_for_demo_data() const {
    httplib::Client c("127.0.0.1", port());
    for (;;) {
      const auto health = c.Get("/api/health");
      if (health && !nlohmann::json::parse(health->body).contains("seeding")) return;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  }

 private:
  std::unique_ptr<hem::server::HttpServer> server_;
  std::thread thread_;
};

const fs::path& data_dir() {
  static const fs::path dir = [] {
    const fs::path d = HEM_BENCH_DATA_DIR;
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

// The demo database as `hem serve` seeds it (about 10 s, once).
const fs::path& demo_database() {
  static const fs::path path = [] {
    const fs::path p = data_dir() / "demo-v1.sqlite";
    if (!fs::exists(p)) {
      const fs::path partial = data_dir() / "demo-v1.partial.sqlite";
      for (const char* suffix : {"", "-wal", "-shm"})
        fs::remove(partial.string() + suffix);
      {
        Server seeding(partial, true);
        seeding.wait_for_demo_data();
      }
      fs::rename(partial, p);
    }
    return p;
  }();
  return path;
}

const fs::path& lab_database() {
  static const fs::path path = [] {
    const auto size = lab_size();
    const fs::path p = data_dir() / ("lab-v1-" + std::to_string(size.samples) + "-" +
                                     std::to_string(size.runs) + ".sqlite");
    if (!fs::exists(p)) {
      const auto start = std::chrono::steady_clock::now();
      const fs::path partial = data_dir() / "lab.partial.sqlite";
      hem::bench::grow_demo_into_lab(demo_database(), partial, size);
      fs::rename(partial, p);
      std::printf("made %s in %.1f s (%.0f MB)\n", p.c_str(),
                  std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
                  static_cast<double>(fs::file_size(p)) / 1e6);
    }
    return p;
  }();
  return path;
}

struct Store {
  fs::path database;
  std::unique_ptr<Server> server;
  std::string search;  // a name search that finds a few samples
  std::string sample;  // "/api/samples/{id}" of a sample with a Table 3 run
};

Store& store(bool lab) {
  static Store demo, lab_store;
  Store& s = lab ? lab_store : demo;
  if (!s.server) {
    s.database = lab ? lab_database() : demo_database();
    s.server = std::make_unique<Server>(s.database, false);
    s.search = lab ? "%2304213" : "216";  // "#04213": ten serials; "216": the demo's three
    // The newest sample with a run of sample 1's configuration (the demo's sample 1 itself).
    httplib::Client c("127.0.0.1", s.server->port());
    const auto page = c.Get("/api/samples?limit=1&sort=-changed&min_runs=1&name_contains=" +
                            std::string("inertia-track-216"));
    const auto id = nlohmann::json::parse(page->body)["samples"][0]["id"].get<long long>();
    s.sample = "/api/samples/" + std::to_string(id);
  }
  return s;
}

void get_loop(benchmark::State& state, bool lab, const std::string& path) {
  Store& s = store(lab);
  httplib::Client c("127.0.0.1", s.server->port());
  c.set_keep_alive(true);
  for (auto _ : state) {
    const auto r = c.Get(path);
    if (!r || r->status != 200) {
      state.SkipWithError(("GET " + path + " failed").c_str());
      return;
    }
    benchmark::DoNotOptimize(r->body.size());
  }
  state.SetItemsProcessed(state.iterations());
}

#define HEM_LAB_BENCHMARK(NAME, PATH)                                     \
  void BM_Lab_##NAME(benchmark::State& state) {                           \
    get_loop(state, true, PATH(true));                                    \
  }                                                                       \
  void BM_Demo_##NAME(benchmark::State& state) {                          \
    get_loop(state, false, PATH(false));                                  \
  }                                                                       \
  BENCHMARK(BM_Lab_##NAME)->Unit(benchmark::kMicrosecond)->UseRealTime(); \
  BENCHMARK(BM_Demo_##NAME)->Unit(benchmark::kMicrosecond)->UseRealTime()

std::string home_page(bool) {
  return "/api/samples?limit=50&sort=-changed";  // what web/js/samples-view.js asks first
}
// The same with as many rows as the demo has (18): the cost of the store's size alone.
std::string home_page_18(bool) {
  return "/api/samples?limit=18&sort=-changed";
}
std::string search(bool lab) {
  return "/api/samples?limit=50&sort=-changed&name_contains=" + store(lab).search;
}
std::string sample_page(bool lab) {
  return store(lab).sample;
}
std::string frf(bool lab) {
  return store(lab).sample + "/frf";
}
std::string plot(bool lab) {
  return store(lab).sample + "/plots/K.svg";
}

HEM_LAB_BENCHMARK(HomePageList, home_page);
HEM_LAB_BENCHMARK(FirstPageOf18, home_page_18);
HEM_LAB_BENCHMARK(NameSearch, search);
HEM_LAB_BENCHMARK(SamplePage, sample_page);
HEM_LAB_BENCHMARK(SampleFrf, frf);
HEM_LAB_BENCHMARK(SamplePlot, plot);

// In the store, no cache: the first page and a sample's points as the server's reads make them.
void store_loop(benchmark::State& state, bool lab, bool points) {
  Store& s = store(lab);
  hem::db::Store db(s.database);
  const auto id = std::stoll(s.sample.substr(s.sample.rfind('/') + 1));
  hem::db::SampleQuery query;
  query.order = hem::db::SampleOrder::last_change;
  query.page.descending = true;
  query.page.limit = 18;  // the demo's whole list: the store's size, not the page's
  for (auto _ : state) {
    if (points)
      benchmark::DoNotOptimize(db.frf_points_of_sample(id).size());
    else
      benchmark::DoNotOptimize(db.list_samples(query).total);
  }
  state.SetItemsProcessed(state.iterations());
}
void BM_Lab_StoreFirstPage(benchmark::State& state) {
  store_loop(state, true, false);
}
void BM_Demo_StoreFirstPage(benchmark::State& state) {
  store_loop(state, false, false);
}
void BM_Lab_StoreFrfPoints(benchmark::State& state) {
  store_loop(state, true, true);
}
void BM_Demo_StoreFrfPoints(benchmark::State& state) {
  store_loop(state, false, true);
}
BENCHMARK(BM_Lab_StoreFirstPage)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_Demo_StoreFirstPage)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_Lab_StoreFrfPoints)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_Demo_StoreFrfPoints)->Unit(benchmark::kMicrosecond)->UseRealTime();

// The home page in Debian's Chromium (tests/bench/home_page_time.mjs, playwright-core of
// tests/e2e): from navigation to the first row of the list, on both servers. Skipped, saying so,
// where node or the browser is missing (the suite's setup installs both).
void home_page_in_chromium() {
  const fs::path script = fs::path(HEM_SOURCE_DIR) / "tests/bench/home_page_time.mjs";
  const fs::path playwright = fs::path(HEM_SOURCE_DIR) / "tests/e2e/node_modules/playwright-core";
  if (!fs::exists("/usr/bin/chromium") || !fs::exists(playwright)) {
    std::printf("  home page in Chromium: skipped (no /usr/bin/chromium or playwright-core)\n");
    return;
  }
  const std::string lab = "http://127.0.0.1:" + std::to_string(store(true).server->port()) + "/";
  const std::string demo = "http://127.0.0.1:" + std::to_string(store(false).server->port()) + "/";
  std::vector<std::string> args{"node", script.string(), lab, demo};
  std::vector<char*> argv;
  for (auto& a : args)
    argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawnp(&pid, "node", nullptr, nullptr, argv.data(), environ) != 0) {
    std::printf("  home page in Chromium: skipped (node not found)\n");
    return;
  }
  int status = 0;
  waitpid(pid, &status, 0);
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<hem::bench::Comparison> comparisons;
  for (const char* name : {"HomePageList", "FirstPageOf18", "NameSearch", "SamplePage", "SampleFrf",
                           "SamplePlot", "StoreFirstPage", "StoreFrfPoints"}) {
    comparisons.push_back({std::string("BM_Lab_") + name, std::string("BM_Demo_") + name,
                           std::string(name) + ": lab vs demo (target >= 0.5x)"});
  }
  const int status = hem::bench::run_with_comparisons(argc, argv, comparisons);
  home_page_in_chromium();
  return status;
}
