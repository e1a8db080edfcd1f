// Where one request ends and the next begins, as hem decides it instead of httplib 0.11
// (request_head.hpp): a body on GET, HEAD or DELETE, the rest of a refused head, or whatever
// follows any refused request was served as a request of its own (a GET /api/health carrying
// "DELETE /api/samples/1" deleted sample 1); Content-Length and the bearer token were
// percent-decoded before use.

#include <httplib.h>

#include <string>
#include <vector>

#include "http_test_server.hpp"
#include "raw_http_client.hpp"
#include "request_head.hpp"

namespace hem::server::framing_test {
namespace {

using namespace std::chrono_literals;
using test::json_of;
using test::RawHttpClient;
using test::RawResponse;
using test::TestServer;

long long create_sample(const TestServer& server) {
  auto c = server.client();
  const auto r = c.Post("/api/samples", R"({"name": "s"})", "application/json");
  EXPECT_EQ(r->status, 201);
  return json_of(r)["id"].get<long long>();
}

bool sample_exists(const TestServer& server, long long id) {
  auto c = server.client();
  return c.Get("/api/samples/" + std::to_string(id))->status == 200;
}

std::string delete_sample(long long id) {
  return "DELETE /api/samples/" + std::to_string(id) + " HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n";
}

// Sends `bytes` on a new connection: the one answer, which must close the connection.
RawResponse refused_and_closed(const TestServer& server, const std::string& bytes) {
  RawHttpClient raw(server.port());
  EXPECT_TRUE(raw.send(bytes));
  const auto r = raw.read_response(5s);
  EXPECT_TRUE(r) << bytes;
  if (!r) return {};
  EXPECT_TRUE(test::contains(r->head, "Connection: close")) << bytes;
  EXPECT_TRUE(raw.closed_within(5s)) << bytes;
  return *r;
}

std::string error_code(const RawResponse& r) {
  return nlohmann::json::parse(r.body)["error"]["code"].get<std::string>();
}

TEST(HttpFraming, ABodyOnGetHeadOrDeleteIsRefusedAndNeverServedAsARequest) {
  TestServer server(test::scratch_options());
  const long long id = create_sample(server);
  const std::string smuggled = delete_sample(id);
  for (const std::string line :
       {"GET /api/health", "HEAD /api/health", "DELETE /api/samples/999999"}) {
    const auto r =
        refused_and_closed(server, line + " HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Length: " +
                                       std::to_string(smuggled.size()) + "\r\n\r\n" + smuggled);
    EXPECT_EQ(r.status, 400) << line;
    EXPECT_EQ(error_code(r), "body_not_allowed") << line;
  }
  EXPECT_TRUE(sample_exists(server, id));
  // An empty body is no body: served as usual.
  RawHttpClient raw(server.port());
  raw.send("GET /api/health HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Length: 0\r\n\r\n");
  EXPECT_EQ(raw.read_response(5s)->status, 200);
}

TEST(HttpFraming, NothingAfterARefusedRequestIsServed) {
  TestServer server(test::scratch_options());
  const long long id = create_sample(server);
  struct Case {
    std::string head;  // followed by the smuggled DELETE
    int status;
  };
  const std::vector<Case> cases = {
      // httplib refused the line and read the rest of the head as the next request.
      {"BREW /api/health HTTP/1.1\r\n", 400},
      {"GET /api/health HTTP/1.1 extra\r\n", 400},
      {"GET /api/health HTTP/2.0\r\n", 505},
      {"GET /api/health HTTP/1.1\r\nHost: 127.0.0.1\r\n folded: x\r\n\r\n", 400},
      {"GET /api/health HTTP/1.1\r\nHost 127.0.0.1\r\n\r\n", 400},
      {"GET /api/health HTTP/1.1\nHost: 127.0.0.1\n\n", 400},
      // Refused by httplib after its head was read (a Range beyond the file), or by a handler.
      {"GET /index.html HTTP/1.1\r\nHost: 127.0.0.1\r\nRange: bytes=99999999-\r\n\r\n", 416},
      {"GET /api/nothing-here HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n", 404},
  };
  for (const auto& [head, status] : cases) {
    const auto r = refused_and_closed(server, head + delete_sample(id));
    EXPECT_EQ(r.status, status) << head;
    EXPECT_TRUE(nlohmann::json::parse(r.body).contains("error")) << head;
  }
  EXPECT_TRUE(sample_exists(server, id));
}

TEST(HttpFraming, ContentLengthIsDecimalDigitsAsSent) {
  TestServer server(test::scratch_options());
  const std::string body = R"({"name": "x"})";
  for (const char* length : {"%31%33", "+13", "0x0d", "13 13", "1_3", "\xD9\xA1\xD9\xA3"}) {
    const auto r = refused_and_closed(
        server, std::string("POST /api/samples HTTP/1.1\r\nHost: 127.0.0.1\r\n") +
                    "Content-Type: application/json\r\nContent-Length: " + length + "\r\n\r\n" +
                    body);
    EXPECT_EQ(r.status, 400) << length;
    EXPECT_EQ(error_code(r), "bad_content_length") << length;
  }
  auto c = server.client();
  EXPECT_EQ(json_of(c.Get("/api/samples"))["samples"].size(), 0u);
}

TEST(HttpFraming, TheBearerTokenIsComparedAsSent) {
  ServerOptions o = test::scratch_options();
  o.api_token = "t%41k+/=";
  TestServer server(o);
  auto c = server.client();
  c.set_bearer_token_auth("t%41k+/=");
  EXPECT_EQ(c.Post("/api/samples", R"({"name": "x"})", "application/json")->status, 201);
  // Its percent-decoded form is another token.
  c.set_bearer_token_auth("tAk+/=");
  EXPECT_EQ(c.Post("/api/samples", R"({"name": "x"})", "application/json")->status, 401);
}

TEST(HttpFraming, HeadsAreTakenApartAsSent) {
  const auto parsed = hem::server::http::parse_request_head(
      "POST /api/x%20y HTTP/1.1\r\nHost:  a  \r\nAuthorization: Bearer %41\r\n"
      "Content-Length: 0012\r\n\r\nbody");
  ASSERT_TRUE(std::holds_alternative<hem::server::http::RequestHead>(parsed));
  const auto& head = std::get<hem::server::http::RequestHead>(parsed);
  EXPECT_EQ(head.method, "POST");
  EXPECT_EQ(head.content_length, 12u);
  ASSERT_EQ(head.headers.size(), 3u);
  EXPECT_EQ(head.headers[0], (std::pair<std::string, std::string>{"Host", "a"}));
  EXPECT_EQ(head.headers[1].second, "Bearer %41");
  const auto status_of = [](std::string_view head_text) {
    const auto result = hem::server::http::parse_request_head(head_text);
    return std::holds_alternative<hem::server::http::Refusal>(result)
               ? std::get<hem::server::http::Refusal>(result).status
               : 0;
  };
  EXPECT_EQ(status_of("GET / HTTP/1.1\r\nContent-Length: 1\r\nContent-Length: 1\r\n\r\n"), 400);
  EXPECT_EQ(status_of("POST / HTTP/1.1\r\nTransfer-Encoding: chunked\r\n\r\n"), 411);
  EXPECT_EQ(status_of("GET / HTTP/1.1\r\nX: a\rb\r\n\r\n"), 400);
  EXPECT_EQ(status_of("GET / HTTP/1.1\r\nX: a\x01"
                      "b\r\n\r\n"),
            400);
  EXPECT_EQ(status_of("GET /" + std::string(9000, 'a') + " HTTP/1.1\r\n\r\n"), 414);
  EXPECT_EQ(status_of("GET / HTTP/1.1\r\nX: " + std::string(9000, 'a') + "\r\n\r\n"), 431);
  EXPECT_EQ(status_of("OPTIONS * HTTP/1.0\r\n\r\n"), 0);
}

}  // namespace
}  // namespace hem::server::framing_test
