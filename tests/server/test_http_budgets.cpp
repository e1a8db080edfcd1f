// What one request, or a crowd of slow peers, may take of the server: ranges (1000 of them made
// httplib build 10 GB of multipart), plans counted before they are made, request bodies within
// a budget over all connections, and workers that no slow peer holds for long and no client
// holds all of (70 slow readers held all 64 workers; 8 of 10 health probes timed out).

#include <httplib.h>

#include <fstream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "http_test_server.hpp"
#include "raw_http_client.hpp"

namespace hem::server::budgets_test {
namespace {

using namespace std::chrono_literals;
using test::json_of;
using test::RawHttpClient;
using test::RawResponse;
using test::TestServer;

// The sanitizer build runs a lighter crowd (each connection costs it far more).
constexpr int kCrowd = HEM_TESTS_SANITIZED ? 20 : 70;

std::string get(std::string_view target, std::string_view extra_headers = "") {
  std::string request = "GET ";
  request.append(target).append(" HTTP/1.1\r\nHost: 127.0.0.1\r\n");
  request.append(extra_headers).append("\r\n");
  return request;
}

std::string post_head(std::string_view target, std::size_t content_length) {
  std::string head = "POST ";
  head.append(target).append(" HTTP/1.1\r\nHost: 127.0.0.1\r\n");
  head.append("Content-Type: application/json\r\nContent-Length: ");
  head.append(std::to_string(content_length)).append("\r\n\r\n");
  return head;
}

std::optional<RawResponse> answer(const TestServer& server, const std::string& request) {
  RawHttpClient raw(server.port());
  raw.send(request);
  return raw.read_response(10s);
}

// A web folder with a file of `bytes` bytes, big.bin: a large static answer.
std::filesystem::path web_with_big_file(std::size_t bytes) {
  const auto web = test::scratch_dir() / "web";
  std::filesystem::create_directories(web);
  std::ofstream(web / "big.bin", std::ios::binary) << std::string(bytes, 'b');
  std::ofstream(web / "index.html") << "<!doctype html><title>hem</title>";
  return web;
}

TEST(HttpBudgets, RangesAreServedOnStaticFilesOnlyAndBounded) {
  ServerOptions o = test::scratch_options();
  o.web_root = web_with_big_file(1000);
  TestServer server(o);
  const std::string index = "<!doctype html><title>hem</title>";
  // 1000 overlapping ranges in a 3 KB request: refused before anything is built.
  std::string many = "Range: bytes=0-";
  for (int i = 1; i < 1000; ++i)
    many += ",0-";
  for (const char* target : {"/api/health", "/big.bin"}) {
    const auto r = answer(server, get(target, many + "\r\n"));
    ASSERT_TRUE(r) << target;
    EXPECT_EQ(r->status, 416) << target;
  }
  // The API answers whole, whatever is asked (ten ranges of an answer made 10 copies of it).
  const auto whole = answer(server, get("/api/health"));
  const auto ranged =
      answer(server, get("/api/health", "Range: bytes=0-,0-,0-,0-,0-,0-,0-,0-\r\n"));
  ASSERT_TRUE(whole && ranged);
  EXPECT_EQ(ranged->status, 200);
  EXPECT_EQ(ranged->body, whole->body);
  EXPECT_FALSE(test::contains(ranged->head, "Content-Range"));
  // A static file's ranges are honoured while they fit the file.
  const auto first_ten = answer(server, get("/index.html", "Range: bytes=0-9\r\n"));
  ASSERT_TRUE(first_ten);
  EXPECT_EQ(first_ten->status, 206);
  EXPECT_EQ(first_ten->body, index.substr(0, 10));
  EXPECT_TRUE(
      test::contains(first_ten->head, "Content-Range: bytes 0-9/" + std::to_string(index.size())));
  const auto tail = answer(server, get("/big.bin", "Range: bytes=-5000\r\n"));
  ASSERT_TRUE(tail);
  EXPECT_EQ(tail->status, 206);
  EXPECT_EQ(tail->body.size(), 1000u);
  const auto two = answer(server, get("/big.bin", "Range: bytes=0-99,500-599\r\n"));
  ASSERT_TRUE(two);
  EXPECT_EQ(two->status, 206);
  EXPECT_TRUE(test::contains(two->head, "multipart/byteranges"));
  EXPECT_GT(two->body.size(), 200u);
  EXPECT_LT(two->body.size(), 200u + 400u);  // the parts' own heads are small
  // More bytes than the file has (overlaps), or a range beyond it: 416.
  for (const char* range : {"bytes=0-,0-", "bytes=0-599,500-999", "bytes=1000-"}) {
    const auto r = answer(server, get("/big.bin", "Range: " + std::string(range) + "\r\n"));
    ASSERT_TRUE(r) << range;
    EXPECT_EQ(r->status, 416) << range;
    EXPECT_EQ(nlohmann::json::parse(r->body)["error"]["code"], "range_not_satisfiable") << range;
  }
}

TEST(HttpBudgets, PlansAndGridsAreCountedBeforeTheyAreMade) {
  TestServer server(test::scratch_options());
  auto c = server.client();
  // 300 amplitudes by a million frequencies: a 4.8 GB plan was made before the check.
  nlohmann::json rig = {{"preset", "sample1"}, {"protocol", "custom"}, {"freq_hz", "1:1000000:1"}};
  rig["amplitudes_mm"] = std::vector<double>(300, 0.5);
  const auto r = c.Post("/api/rig", rig.dump(), "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 422);
  EXPECT_TRUE(test::contains(r->body, "amplitudes_mm (300) by freq_hz (1000000)")) << r->body;
  const nlohmann::json grid = {
      {"preset", "sample1"}, {"amplitudes_mm", {0.1, 0.5, 1.0}}, {"freq_hz", "1:1e15:1"}};
  const auto s = c.Post("/api/simulate", grid.dump(), "application/json");
  ASSERT_TRUE(s);
  EXPECT_EQ(s->status, 422);
  EXPECT_TRUE(test::contains(s->body, "more than 200000 points")) << s->body;
  // A list in a body is counted before it is copied.
  nlohmann::json listed = {{"preset", "sample1"}, {"amplitudes_mm", {1.0}}};
  listed["frequencies_hz"] = std::vector<double>(200'001, 10.0);
  const auto l = c.Post("/api/simulate", listed.dump(), "application/json");
  ASSERT_TRUE(l);
  EXPECT_EQ(l->status, 422);
  EXPECT_TRUE(test::contains(l->body, "frequencies_hz has 200001 items, at most 200000"))
      << l->body;
  EXPECT_EQ(json_of(c.Get("/api/samples"))["samples"].size(), 0u);
}

TEST(HttpBudgets, ABodyBeyondTheBudgetIsRefusedAtOnceUntilThereIsRoom) {
  ServerOptions o = test::scratch_options();
  o.max_body_bytes = 1 << 20;
  o.body_budget_bytes = 1 << 20;
  TestServer server(o);
  const std::string body = R"({"name": ")" + std::string(700'000, 'x') + R"("})";
  // The first body is being received (half of it has come) ...
  RawHttpClient first(server.port());
  ASSERT_TRUE(first.send(post_head("/api/samples", body.size()) + body.substr(0, body.size() / 2)));
  std::this_thread::sleep_for(300ms);  // for its head to be read: not an assertion
  // ... and a second would not fit beside it: 503 with Retry-After, before its body is sent.
  RawHttpClient second(server.port());
  ASSERT_TRUE(second.send(post_head("/api/samples", body.size())));
  const auto refused = second.read_response(5s);
  ASSERT_TRUE(refused);
  EXPECT_EQ(refused->status, 503);
  EXPECT_TRUE(test::contains(refused->head, "Retry-After: 1"));
  EXPECT_EQ(nlohmann::json::parse(refused->body)["error"]["code"], "server_busy");
  EXPECT_TRUE(second.closed_within(5s));
  // Once the first is done, there is room again.
  ASSERT_TRUE(first.send(body.substr(body.size() / 2)));
  const auto done = first.read_response(10s);
  ASSERT_TRUE(done);
  EXPECT_NE(done->status, 503);
  // The first's bytes are given back when its request is done, just after its answer went.
  std::optional<RawResponse> again;
  for (int attempt = 0; attempt < 50 && (!again || again->status == 503); ++attempt) {
    if (attempt > 0) std::this_thread::sleep_for(20ms);
    again = answer(server, post_head("/api/samples", body.size()) + body);
  }
  ASSERT_TRUE(again);
  EXPECT_NE(again->status, 503) << "the budget was not given back after the first body";
}

// A client that sends its whole upload before it reads (no Expect: 100-continue) must see the
// refusal: closing on its unread bytes reset the connection in the middle of its send.
TEST(HttpBudgets, ARefusedUploadIsReadToItsEndSoTheClientSeesTheAnswer) {
  ServerOptions o = test::scratch_options();
  o.max_body_bytes = 1 << 20;
  o.body_budget_bytes = 1 << 20;
  TestServer server(o);
  const std::string body(std::size_t{16} << 20, 'x');  // more than the socket buffers hold
  RawHttpClient raw(server.port());
  ASSERT_TRUE(raw.send(post_head("/api/samples", body.size()) + body))
      << "the server closed the connection while the upload was being sent";
  const auto r = raw.read_response(10s);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 413);
  EXPECT_TRUE(raw.closed_within(5s));
}

// Each slow reader asks for a file far larger than the socket buffers hold, and reads nothing.
std::vector<std::unique_ptr<RawHttpClient>> slow_readers(const TestServer& server, int count,
                                                         const std::string& address) {
  std::vector<std::unique_ptr<RawHttpClient>> readers;
  for (int i = 0; i < count; ++i) {
    readers.push_back(std::make_unique<RawHttpClient>(server.port(), address, 4096));
    EXPECT_TRUE(readers.back()->send(get("/big.bin")));
  }
  return readers;
}

// Senders that announce a body of 100 kB and send one byte of it.
std::vector<std::unique_ptr<RawHttpClient>> slow_senders(const TestServer& server, int count,
                                                         const std::string& address) {
  std::vector<std::unique_ptr<RawHttpClient>> senders;
  for (int i = 0; i < count; ++i) {
    senders.push_back(std::make_unique<RawHttpClient>(server.port(), address));
    EXPECT_TRUE(senders.back()->send(post_head("/api/samples", 100'000) + "{"));
  }
  return senders;
}

// `probes` health probes, one after the other, each answered 200 within `timeout_s` (a guard,
// not a measure) while `crowd` (what holds the server meanwhile, for the message).
void expect_health_answered(const TestServer& server, int probes, int timeout_s,
                            const std::string& crowd) {
  for (int probe = 0; probe < probes; ++probe) {
    httplib::Client c("127.0.0.1", server.port());
    c.set_read_timeout(timeout_s, 0);
    const auto r = c.Get("/api/health");
    ASSERT_TRUE(r) << "health probe " << probe << " not answered while " << crowd;
    EXPECT_EQ(r->status, 200);
  }
}

TEST(HttpSlowPeers, SlowReadersAndSendersLeaveWorkersForTheOthers) {
  ServerOptions o = test::scratch_options();
  o.web_root = web_with_big_file(std::size_t{8} << 20);
  o.threads = 12;
  o.max_workers_per_client = 4;  // each attacking address holds 4 of them
  o.transfer_grace_s = 60;       // the slow peers are not dropped during this test
  TestServer server(o);
  auto readers = slow_readers(server, kCrowd, "127.0.0.2");
  auto senders = slow_senders(server, kCrowd, "127.0.0.3");
  std::this_thread::sleep_for(300ms);  // for their requests to reach the workers
  // Before, they held every worker until they went: a probe waited for them.
  expect_health_answered(server, 5, 20,
                         std::to_string(kCrowd) + " slow readers and " + std::to_string(kCrowd) +
                             " slow senders were connected");
  readers.clear();  // their workers are free at once (the reads and writes fail)
  senders.clear();
}

// Peers from as many addresses (an IPv6 network has more than any cap counts): no per-client
// cap applies, and the pace drops them only after its grace; but no more than half the workers
// wait on stalled peers at once, so the others go on serving.
TEST(HttpSlowPeers, SlowReadersFromManyAddressesLeaveWorkersForTheOthers) {
  ServerOptions o = test::scratch_options();
  o.web_root = web_with_big_file(std::size_t{8} << 20);
  // Fewer in the sanitizer build, where each reader's 8 MiB file is read ten times slower.
  o.threads = HEM_TESTS_SANITIZED ? 8 : 16;
  o.transfer_grace_s = 60;
  TestServer server(o);
  const int kAddresses = o.threads + (HEM_TESTS_SANITIZED ? 2 : 8);  // more than the workers
  std::vector<std::unique_ptr<RawHttpClient>> readers;
  for (int i = 0; i < kAddresses; ++i) {
    auto more = slow_readers(server, 1, "127.0.1." + std::to_string(10 + i));
    readers.push_back(std::move(more.front()));
  }
  std::this_thread::sleep_for(300ms);  // for their requests to reach the workers
  expect_health_answered(
      server, 3, 60,
      std::to_string(kAddresses) + " slow readers from as many addresses were connected");
  readers.clear();
}

TEST(HttpSlowPeers, SlowReadersAndSlowSendersAreDropped) {
  ServerOptions o = test::scratch_options();
  o.web_root = web_with_big_file(std::size_t{8} << 20);
  o.threads = 8;
  o.transfer_grace_s = 1;
  o.min_transfer_bytes_per_s = 16 << 20;
  TestServer server(o);
  // Twice the workers the address may hold, so that half wait and are served (and dropped)
  // after the first half; one round in the sanitizer build.
  constexpr int kEach = HEM_TESTS_SANITIZED ? 4 : 8;
  auto readers = slow_readers(server, kEach, "127.0.0.2");
  auto senders = slow_senders(server, kEach, "127.0.0.3");
  // Before, each was waited for up to the 30 s I/O timeout of every read and write, forever
  // for a reader: now they are closed once behind the minimum rate.
  for (auto& reader : readers)
    EXPECT_TRUE(reader->reset_within(20s)) << "a slow reader was not dropped";
  for (auto& sender : senders)
    EXPECT_TRUE(sender->closed_within(20s)) << "a slow sender was not dropped";
  auto c = server.client();
  EXPECT_EQ(c.Get("/api/health")->status, 200);
  EXPECT_EQ(json_of(c.Get("/api/samples"))["samples"].size(), 0u);
}

}  // namespace
}  // namespace hem::server::budgets_test
