// What an attack study did to `hem serve`, as regression tests on a real server on loopback:
// requests that killed it (ill-formed UTF-8 in a path or body, deep JSON), that held its
// workers (slow headers, a Content-Length never sent), that it mishandled (pipelining, two
// Content-Lengths), that a web page could send it (simple-request CSRF, DNS rebinding), and
// options that could not work (a port in use, the database inside the served folder).

#include <httplib.h>

#include <atomic>
#include <chrono>
#include <memory>
#include <thread>
#include <vector>

#include "hem/io/text.hpp"
#include "http_test_server.hpp"
#include "raw_http_client.hpp"
#include "request_guard.hpp"

namespace hem::server {
namespace {

using namespace std::chrono_literals;
using test::json_of;
using test::RawHttpClient;
using test::TestServer;

std::string get(std::string_view target, std::string_view extra_headers = "") {
  std::string request = "GET ";
  request.append(target).append(" HTTP/1.1\r\nHost: 127.0.0.1\r\n");
  request.append(extra_headers).append("\r\n");
  return request;
}

std::string post(std::string_view target, std::string_view type, std::string_view body) {
  std::string request = "POST ";
  request.append(target).append(" HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: ");
  request.append(type).append("\r\nContent-Length: ").append(std::to_string(body.size()));
  request.append("\r\n\r\n").append(body);
  return request;
}

// A minimal valid hem-frf upload with `comment` as its second line.
std::string frf_csv(const std::string& comment) {
  return "# hem-frf v1\n" + comment +
         "\namplitude_mm,frequency_hz,k_n_per_mm,k2_n_per_mm\n1,10,250,40\n1,20,260,50\n";
}

long long create_sample(const TestServer& server) {
  auto c = server.client();
  const auto r = c.Post("/api/samples", R"({"name": "s"})", "application/json");
  EXPECT_EQ(r->status, 201);
  return json_of(r)["id"].get<long long>();
}

std::size_t run_count(const TestServer& server, long long id) {
  auto c = server.client();
  const auto r = c.Get("/api/samples/" + std::to_string(id) + "/runs");
  EXPECT_EQ(r->status, 200);
  return json_of(r)["runs"].size();
}

void expect_alive(const TestServer& server) {
  auto c = server.client();
  const auto r = c.Get("/api/health");
  ASSERT_TRUE(r) << "the server no longer answers";
  EXPECT_EQ(r->status, 200);
}

TEST(HttpHardening, IllFormedUtf8InAPathIsA400AndTheServerLives) {
  TestServer server(test::scratch_options());
  // Each of these aborted the process (the error message could not be serialised) or was 500.
  for (const char* target :
       {"/api/x%FF", "/%c0%ae%c0%ae/etc/passwd", "/api/samples/%ED%A0%80", "/index%FE.html"}) {
    RawHttpClient raw(server.port());
    ASSERT_TRUE(raw.send(get(target)));
    const auto r = raw.read_response();
    ASSERT_TRUE(r) << target;
    EXPECT_EQ(r->status, 400) << target;
    EXPECT_TRUE(is_valid_utf8(r->body)) << target;
    EXPECT_EQ(nlohmann::json::parse(r->body)["error"]["code"], "bad_path") << target;
  }
  expect_alive(server);
}

TEST(HttpHardening, IllFormedUtf8InAQueryOrUploadIsRefusedAndNothingIsStored) {
  TestServer server(test::scratch_options());
  const long long id = create_sample(server);
  const std::string runs = "/api/samples/" + std::to_string(id) + "/runs";
  {
    RawHttpClient raw(server.port());
    ASSERT_TRUE(raw.send(post(runs + "?file_name=a%FFb.csv", "text/csv", frf_csv("# rig: 1"))));
    const auto r = raw.read_response();
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 400);
    EXPECT_TRUE(test::contains(r->body, "file_name"));
  }
  {
    // A German operator's name in latin-1 in a comment line.
    RawHttpClient raw(server.port());
    ASSERT_TRUE(raw.send(post(runs, "text/csv", frf_csv("# operator: M\xFCller"))));
    const auto r = raw.read_response();
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 400);
    EXPECT_TRUE(test::contains(r->body, "line 2 is not valid UTF-8 (byte 0xFC"));
  }
  EXPECT_EQ(run_count(server, id), 0u);
  auto c = server.client();
  EXPECT_EQ(c.Get("/api/samples/" + std::to_string(id))->status, 200);
  // The same file in UTF-8 is taken.
  EXPECT_EQ(c.Post(runs, frf_csv("# operator: M\xC3\xBCller"), "text/csv")->status, 201);
  EXPECT_EQ(run_count(server, id), 1u);
}

TEST(HttpHardening, IllFormedOrDeepJsonBodiesAre400) {
  TestServer server(test::scratch_options());
  auto c = server.client();
  const auto latin1 = c.Post("/api/samples", "{\"name\": \"M\xFCller\"}", "application/json");
  EXPECT_EQ(latin1->status, 400);
  EXPECT_TRUE(is_valid_utf8(latin1->body));
  // 100,000 levels overflowed the stack of a worker.
  const std::string deep = std::string(100'000, '[') + std::string(100'000, ']');
  const auto r = c.Post("/api/simulate", deep, "application/json");
  EXPECT_EQ(r->status, 400);
  EXPECT_TRUE(test::contains(r->body, "nests deeper than 64 levels"));
  EXPECT_EQ(json_of(c.Get("/api/samples"))["samples"].size(), 0u);
  expect_alive(server);
}

TEST(HttpHardening, PipelinedRequestsAreAllAnswered) {
  TestServer server(test::scratch_options());
  RawHttpClient raw(server.port());
  std::string ten;
  for (int i = 0; i < 10; ++i)
    ten += get("/api/health");
  ASSERT_TRUE(raw.send(ten));
  for (int i = 0; i < 10; ++i) {
    const auto r = raw.read_response(5s);
    ASSERT_TRUE(r) << "answer " << i + 1 << " of 10 missing";
    EXPECT_EQ(r->status, 200);
  }
}

TEST(HttpHardening, BadFramingIsRefusedAtOnceAndTheConnectionClosed) {
  TestServer server(test::scratch_options());
  struct Case {
    std::string head;
    int status;
  };
  const std::vector<Case> cases = {
      {"Content-Type: application/json\r\nContent-Length: 2\r\nContent-Length: 40\r\n", 400},
      {"Content-Type: application/json\r\nContent-Length: -1\r\n", 400},
      {"Content-Type: application/json\r\nContent-Length: 1e3\r\n", 400},
      // A body the client announces and never sends held a worker for the read timeout.
      {"Content-Type: application/json\r\nContent-Length: 99999999999999\r\n", 413},
      {"Content-Type: application/json\r\nTransfer-Encoding: chunked\r\n", 411},
      {"Content-Type: application/json\r\n", 411},
  };
  for (const auto& [head, status] : cases) {
    RawHttpClient raw(server.port());
    ASSERT_TRUE(raw.send("POST /api/samples HTTP/1.1\r\nHost: 127.0.0.1\r\n" + head + "\r\n"));
    const auto r = raw.read_response(5s);  // without waiting for a body
    ASSERT_TRUE(r) << head;
    EXPECT_EQ(r->status, status) << head;
    EXPECT_TRUE(test::contains(r->head, "Connection: close")) << head;
    EXPECT_TRUE(raw.closed_within(5s)) << head;
  }
  auto c = server.client();
  EXPECT_EQ(json_of(c.Get("/api/samples"))["samples"].size(), 0u);
}

TEST(HttpHardening, SlowHeadersHoldNoWorkerAndTimeOut) {
  ServerOptions o = test::scratch_options();
  o.threads = 4;  // fewer workers than slow clients, by far
  o.head_timeout_s = 2;
  TestServer server(o);
  // 100 clients from another address send their heads a byte at a time.
  std::vector<std::unique_ptr<RawHttpClient>> slow;
  for (int i = 0; i < 100; ++i) {
    slow.push_back(std::make_unique<RawHttpClient>(server.port(), "127.0.0.2"));
    ASSERT_TRUE(slow.back()->send("G"));
  }
  std::this_thread::sleep_for(200ms);
  for (auto& s : slow)
    s->send("E");
  // A normal client is served while they dribble.
  const auto start = std::chrono::steady_clock::now();
  httplib::Client c("127.0.0.1", server.port());
  c.set_read_timeout(1, 0);
  c.set_connection_timeout(1, 0);
  const auto r = c.Get("/api/health");
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_TRUE(r) << "a normal client was not served while 100 slow ones held connections";
  EXPECT_EQ(r->status, 200);
  EXPECT_LT(seconds, 1.0);
  // Past the head deadline each slow client is answered 408 and closed.
  int timed_out = 0;
  for (auto& s : slow) {
    const auto answer = s->read_response(5s);
    if (answer && answer->status == 408 && s->closed_within(2s)) ++timed_out;
  }
  EXPECT_EQ(timed_out, 100);
}

// A client that sends a byte every millisecond is never idle for long: if a worker waited for
// its next byte (as it waits 2 ms for a new request), twenty such clients would hold the one
// worker here all the time (a normal request took 0.4-1.5 s before).
TEST(HttpHardening, DribbledHeadsHoldNoWorkerBetweenBytes) {
  constexpr int kDribblers = 20;
  ServerOptions o = test::scratch_options();
  o.threads = 1;
  TestServer server(o);
  std::vector<std::unique_ptr<RawHttpClient>> dribblers;
  for (int i = 0; i < kDribblers; ++i) {
    dribblers.push_back(std::make_unique<RawHttpClient>(server.port(), "127.0.0.2"));
    dribblers.back()->send("GET /api/health HTTP/1.1\r\nX-Pad: ");
  }
  std::atomic<bool> done{false};
  std::thread dribble([&] {
    while (!done) {
      for (auto& d : dribblers)
        d->send("a");
      std::this_thread::sleep_for(1ms);
    }
  });
  std::this_thread::sleep_for(300ms);
  const auto start = std::chrono::steady_clock::now();
  httplib::Client c("127.0.0.1", server.port());
  c.set_read_timeout(2, 0);
  const auto r = c.Get("/api/health");
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  done = true;
  dribble.join();
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_LT(seconds, 1.0);
}

TEST(HttpHardening, ConnectionsPerClientAreCapped) {
  ServerOptions o = test::scratch_options();
  o.max_connections_per_client = 4;
  TestServer server(o);
  std::vector<std::unique_ptr<RawHttpClient>> held;
  for (int i = 0; i < 4; ++i) {
    held.push_back(std::make_unique<RawHttpClient>(server.port(), "127.0.0.3"));
    ASSERT_TRUE(held.back()->send(get("/api/health")));
    ASSERT_TRUE(held.back()->read_response());  // served, and kept open
  }
  RawHttpClient fifth(server.port(), "127.0.0.3");
  const auto refused = fifth.read_response(5s);
  ASSERT_TRUE(refused);
  EXPECT_EQ(refused->status, 503);
  EXPECT_TRUE(test::contains(refused->body, "too_many_connections"));
  expect_alive(server);  // another address is served
  held.pop_back();       // one closes: a place is free again
  for (int attempt = 0; attempt < 50; ++attempt) {
    RawHttpClient again(server.port(), "127.0.0.3");
    again.send(get("/api/health"));
    if (const auto r = again.read_response(2s); r && r->status == 200) return;
    std::this_thread::sleep_for(20ms);
  }
  ADD_FAILURE() << "no connection from 127.0.0.3 was served after one of four closed";
}

TEST(HttpHardening, AHeadTooLargeIs431) {
  TestServer server(test::scratch_options());
  RawHttpClient raw(server.port());
  std::string head = "GET /api/health HTTP/1.1\r\nHost: 127.0.0.1\r\n";
  for (int i = 0; i < 2000; ++i)
    head += "X-Filler-" + std::to_string(i) + ": " + std::string(40, 'x') + "\r\n";
  raw.send(head);  // no blank line yet: the head goes on and on
  const auto r = raw.read_response(5s);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 431);
}

TEST(HttpHardening, TheHostMustNameThisServer) {
  ServerOptions o = test::scratch_options();
  o.allowed_hosts = {"hem.lab.example"};
  TestServer server(o);
  const auto status_for = [&](std::string_view host) {
    RawHttpClient raw(server.port());
    std::string request = "GET /api/health HTTP/1.1\r\n";
    if (!host.empty()) request.append("Host: ").append(host).append("\r\n");
    raw.send(request + "\r\n");
    const auto r = raw.read_response(5s);
    return r ? r->status : 0;
  };
  // DNS rebinding: a page of attacker.example whose name now resolves to 127.0.0.1.
  EXPECT_EQ(status_for("attacker.example"), 421);
  EXPECT_EQ(status_for("attacker.example:" + std::to_string(server.port())), 421);
  EXPECT_EQ(status_for(""), 421);
  EXPECT_EQ(status_for("localhost:" + std::to_string(server.port())), 200);
  EXPECT_EQ(status_for("127.0.0.1"), 200);
  EXPECT_EQ(status_for("[::1]:8080"), 200);
  EXPECT_EQ(status_for("HEM.lab.example:8080"), 200);
}

TEST(HttpHardening, WritesNeedAContentTypeNoWebPageCanSendUnasked) {
  TestServer server(test::scratch_options());
  const long long id = create_sample(server);
  const std::string identify = "/api/samples/" + std::to_string(id) + "/identify";
  for (const char* type : {"text/plain", "application/x-www-form-urlencoded",
                           "multipart/form-data; boundary=x", "application/jsonx"}) {
    RawHttpClient raw(server.port());
    raw.send(post(identify, type, ""));
    const auto r = raw.read_response(5s);
    ASSERT_TRUE(r) << type;
    EXPECT_EQ(r->status, 415) << type;
  }
  RawHttpClient raw(server.port());
  raw.send(
      "POST /api/samples HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Length: 13\r\n\r\n"
      R"({"name":"x"})");
  ASSERT_EQ(raw.read_response(5s)->status, 415);
  auto c = server.client();
  EXPECT_EQ(json_of(c.Get("/api/samples"))["samples"].size(), 1u);
  EXPECT_EQ(
      json_of(c.Get("/api/samples/" + std::to_string(id) + "/identifications"))["identifications"]
          .size(),
      0u);
}

TEST(HttpHardening, TokenComparisonIsConstantTimeAndExact) {
  EXPECT_TRUE(http::constant_time_equal("Bearer abc", "Bearer abc"));
  EXPECT_FALSE(http::constant_time_equal("Bearer abd", "Bearer abc"));
  EXPECT_FALSE(http::constant_time_equal("Bearer ab", "Bearer abc"));
  EXPECT_FALSE(http::constant_time_equal("Bearer abcd", "Bearer abc"));
  EXPECT_FALSE(http::constant_time_equal("", "Bearer abc"));
  ServerOptions o = test::scratch_options();
  o.api_token = "s3cret";
  TestServer server(o);
  auto c = server.client();
  EXPECT_EQ(c.Post("/api/samples", R"({"name": "x"})", "application/json")->status, 401);
  c.set_bearer_token_auth("s3cre");
  EXPECT_EQ(c.Post("/api/samples", R"({"name": "x"})", "application/json")->status, 401);
  c.set_bearer_token_auth("s3cret");
  EXPECT_EQ(c.Post("/api/samples", R"({"name": "x"})", "application/json")->status, 201);
}

TEST(HttpHardening, ASecondServerCannotTakeAPortInUse) {
  TestServer first(test::scratch_options());
  ServerOptions o = test::options_at(test::test_dir() / "second.sqlite");
  o.port = first.port();
  o.web_root = std::filesystem::path(HEM_SOURCE_DIR) / "web";
  EXPECT_THROW(HttpServer second(o), hem::Error);
  expect_alive(first);
}

TEST(HttpHardening, TheDatabaseMayNotLieInsideTheServedFolder) {
  const auto web = test::scratch_dir() / "site";
  std::filesystem::create_directories(web / "data");
  ServerOptions o = test::options_at(web / "data" / "hem.sqlite");
  o.web_root = web;
  o.port = 0;
  const std::string message = test::invalid_input_message([&] { HttpServer server(o); });
  EXPECT_TRUE(test::contains(message, "inside the served folder"));
  EXPECT_FALSE(std::filesystem::exists(web / "data" / "hem.sqlite"));
  o.web_root = web / "data" / "..";  // the same folder, spelt otherwise
  EXPECT_THROW(HttpServer server(o), hem::InvalidInput);
}

TEST(HttpHardening, HostNamesAreTakenApartAsBrowsersSendThem) {
  EXPECT_EQ(http::host_name_of("localhost:8080"), "localhost");
  EXPECT_EQ(http::host_name_of("[::1]:8080"), "::1");
  EXPECT_EQ(http::host_name_of("Example.ORG."), "example.org");
  EXPECT_EQ(http::host_name_of("::1"), "::1");
}

}  // namespace
}  // namespace hem::server
