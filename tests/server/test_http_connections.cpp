// How the server holds up to many clients at once: connections opened together are all taken
// (the listen backlog), idle keep-alive connections do not keep a new client waiting (the
// worker pool), a client keeps its connection for many requests, and answers go out
// uncompressed even to clients that offer Brotli (which cost 66 ms a FRF).

#include <httplib.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "http_test_server.hpp"

namespace hem::server {
namespace {

using test::json_of;
using test::TestServer;

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// With httplib's backlog of 5, a burst of connections overflowed the accept queue and the
// kernel dropped handshakes that the clients repeated a second later.
TEST(HttpConnections, ManyClientsConnectingAtOnceAreServedWithoutRetries) {
  TestServer server(test::scratch_options());
  constexpr int kClients = 64;
  std::mutex mutex;
  std::condition_variable start;
  bool go = false;
  std::atomic<int> ok{0};
  std::vector<double> seconds(kClients, 99);
  std::vector<std::thread> clients;
  for (int i = 0; i < kClients; ++i) {
    clients.emplace_back([&, i] {
      httplib::Client c("127.0.0.1", server.port());
      c.set_connection_timeout(5, 0);
      {
        std::unique_lock lock(mutex);
        start.wait(lock, [&] { return go; });
      }
      const auto t0 = Clock::now();
      const auto r = c.Get("/api/health");
      seconds[i] = seconds_since(t0);
      if (r && r->status == 200 && json_of(r)["status"] == "ok") ++ok;
    });
  }
  {
    const std::lock_guard lock(mutex);
    go = true;
  }
  start.notify_all();
  for (auto& t : clients)
    t.join();
  EXPECT_EQ(ok.load(), kClients);
  // A repeated handshake costs at least 1 s (the initial retransmission timeout).
  EXPECT_LT(*std::max_element(seconds.begin(), seconds.end()), 0.5);
}

// httplib serves a connection on one worker for its life, idle keep-alive time included (5 s):
// with the old 8 workers, eight idle browser connections made the next client wait 5 s.
TEST(HttpConnections, IdleKeepAliveConnectionsDoNotKeepANewClientWaiting) {
  TestServer server(test::scratch_options());
  constexpr int kIdle = 16;  // two browsers' worth (six connections a host each) and more
  std::vector<std::unique_ptr<httplib::Client>> idle;
  for (int i = 0; i < kIdle; ++i) {
    idle.push_back(std::make_unique<httplib::Client>("127.0.0.1", server.port()));
    idle.back()->set_keep_alive(true);
    const auto r = idle.back()->Get("/api/health");
    ASSERT_TRUE(r && r->status == 200);
  }
  const auto t0 = Clock::now();
  const auto r = server.client().Get("/api/health");
  const double waited = seconds_since(t0);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_LT(waited, 1.0);
  // The idle ones are still open and served.
  for (auto& c : idle)
    EXPECT_EQ(c->Get("/api/health")->status, 200);
}

// One connection for many requests: httplib's default closed it after every fifth.
TEST(HttpConnections, AKeepAliveClientKeepsItsConnectionFor100Requests) {
  TestServer server(test::scratch_options());
  httplib::Client c("127.0.0.1", server.port());
  c.set_keep_alive(true);
  int connections = 0;
  c.set_socket_options([&](socket_t) { ++connections; });
  std::string keep_alive;
  for (int i = 0; i < 99; ++i) {
    const auto r = c.Get("/api/health");
    ASSERT_TRUE(r && r->status == 200) << i;
    keep_alive = r->get_header_value("Keep-Alive");
  }
  EXPECT_EQ(connections, 1);
  EXPECT_EQ(keep_alive, "timeout=5, max=100");
}

TEST(HttpConnections, AnswersAreNotCompressedEvenWhenTheClientOffersIt) {
  ServerOptions o = test::scratch_options();
  TestServer server(o);
  auto c = server.client();
  const auto rig = c.Post("/api/rig",
                          R"({"preset": "sample1", "protocol": "custom", "amplitudes_mm": [0.4, 1],
                              "freq_hz": "10:22:2", "seed": 2})",
                          "application/json");
  ASSERT_EQ(rig->status, 201) << rig->body;
  const std::string sample =
      "/api/samples/" + std::to_string(json_of(rig)["sample"]["id"].get<long long>());
  for (const std::string& path :
       std::vector<std::string>{sample + "/frf", sample + "/plots/K.svg", "/index.html"}) {
    const auto plain = c.Get(path);
    const auto offered = c.Get(path, {{"Accept-Encoding", "gzip, deflate, br"}});
    ASSERT_TRUE(plain && offered);
    EXPECT_EQ(offered->status, 200) << path;
    EXPECT_FALSE(offered->has_header("Content-Encoding")) << path;
    EXPECT_EQ(offered->body.size(), plain->body.size()) << path;
    EXPECT_EQ(offered->body, plain->body) << path;
  }
  // The FRF of 14 dwells, as JSON: about 5 kB (Brotli would have made it 1.5 kB).
  const auto frf = c.Get(sample + "/frf", {{"Accept-Encoding", "br"}});
  EXPECT_EQ(json_of(frf)["points"].size(), 14u);
  EXPECT_GT(frf->body.size(), 3000u);
}

}  // namespace
}  // namespace hem::server
