// The HTTP server over loopback: health, the stateless model endpoints, the error shape, body
// limit, static files that never leave the web folder, and the write token.

#include <httplib.h>

#include "hem/model/equivalent_linear.hpp"
#include "hem/model/presets.hpp"
#include "hem/support/error.hpp"
#include "hem/support/units.hpp"
#include "http_test_server.hpp"

namespace hem::server {
namespace {

using test::json_of;
using test::TestServer;

ServerOptions options_in_scratch() {
  ServerOptions o;
  o.database = test::scratch_dir() / "hem.sqlite";
  o.seed_demo_data = false;
  return o;
}

void expect_error(const httplib::Result& r, int status, const std::string& code) {
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, status) << r->body;
  const auto body = nlohmann::json::parse(r->body);
  EXPECT_EQ(body["error"]["code"], code) << r->body;
  EXPECT_FALSE(body["error"]["message"].get<std::string>().empty());
}

TEST(HttpServer, HealthAndPresets) {
  TestServer server(options_in_scratch());
  auto c = server.client();
  const auto health = c.Get("/api/health");
  ASSERT_TRUE(health);
  EXPECT_EQ(health->status, 200);
  EXPECT_EQ(json_of(health)["status"], "ok");
  EXPECT_EQ(json_of(health)["version"], HEM_VERSION);
  const auto list = json_of(c.Get("/api/presets"))["presets"];
  ASSERT_EQ(list.size(), presets().size());
  EXPECT_EQ(list[0]["name"], "inertia-track-216");
  EXPECT_NEAR(list[0]["fn_hz"].get<double>(), 16.5, 0.05);
}

TEST(HttpServer, SimulateEqualsTheModel) {
  TestServer server(options_in_scratch());
  const nlohmann::json body = {
      {"preset", "sample1"}, {"amplitudes_mm", {0.4, 1.0}}, {"freq_hz", "10:20:5"}};
  const auto r = server.client().Post("/api/simulate", body.dump(), "application/json");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  const auto points = json_of(r)["points"];
  ASSERT_EQ(points.size(), 6u);
  const EquivalentLinearModel model(preset("sample1").params);
  for (const auto& p : points) {
    const auto k = model.stiffness(p["frequency_hz"], units::mm_to_m(p["amplitude_mm"])) * 1e-3;
    EXPECT_DOUBLE_EQ(p["k_n_per_mm"].get<double>(), k.real());
    EXPECT_DOUBLE_EQ(p["k2_n_per_mm"].get<double>(), k.imag());
  }
  // The time domain, with a params object instead of a preset.
  nlohmann::json td = {{"params", nlohmann::json::parse(test::run_hem("presets sample1").out)},
                       {"amplitudes_mm", {1.0}},
                       {"frequencies_hz", {16}},
                       {"method", "time-domain"}};
  const auto t = json_of(server.client().Post("/api/simulate", td.dump(), "application/json"));
  EXPECT_NEAR(t["points"][0]["k_n_per_mm"].get<double>(), 518.5887642, 5e-4);
}

TEST(HttpServer, BadRequestsGetTheErrorShape) {
  ServerOptions o = options_in_scratch();
  o.max_body_bytes = 4096;
  TestServer server(o);
  auto c = server.client();
  expect_error(c.Post("/api/simulate", "{not json", "application/json"), 400, "invalid_json");
  expect_error(c.Post("/api/simulate", "preset=sample1", "application/x-www-form-urlencoded"), 415,
               "unsupported_media_type");
  const auto unknown =
      c.Post("/api/simulate",
             R"({"preset": "sample1", "amplitudes_mm": [1], "freq_hz": "10", "colour": "red"})",
             "application/json");
  expect_error(unknown, 400, "invalid_input");
  EXPECT_NE(unknown->body.find("unknown key 'colour'"), std::string::npos);
  expect_error(
      c.Post("/api/simulate", R"({"preset": "sample1", "amplitudes_mm": "1"})", "application/json"),
      400, "invalid_input");
  expect_error(
      c.Post("/api/simulate", R"({"preset": "nope", "amplitudes_mm": [1], "freq_hz": "1"})",
             "application/json"),
      404, "not_found");
  expect_error(c.Post("/api/simulate", std::string(5000, ' '), "application/json"), 413,
               "payload_too_large");
  expect_error(c.Get("/api/nothing-here"), 404, "not_found");
  // Too much work for one request is refused, not queued.
  expect_error(c.Post("/api/simulate",
                      R"({"preset": "sample1", "amplitudes_mm": [1], "freq_hz": "1:200:0.01",)"
                      R"( "method": "time-domain"})",
                      "application/json"),
               400, "invalid_input");
}

TEST(HttpServer, StaticFilesStayInTheWebFolder) {
  ServerOptions o = options_in_scratch();
  const auto web = test::test_dir() / "web";
  std::filesystem::create_directories(web / "css");
  test::write_file(web / "index.html", "<html>hem</html>");
  test::write_file(web / "css" / "site.css", "body{}");
  test::write_file(test::test_dir() / "secret.txt", "do not serve");
  o.web_root = web;
  TestServer server(o);
  auto c = server.client();
  const auto index = c.Get("/");
  ASSERT_TRUE(index);
  EXPECT_EQ(index->status, 200);
  EXPECT_EQ(index->body, "<html>hem</html>");
  EXPECT_EQ(index->get_header_value("Content-Type"), "text/html; charset=utf-8");
  EXPECT_EQ(c.Get("/css/site.css")->body, "body{}");
  for (const std::string path : {"/../secret.txt", "/%2e%2e/secret.txt", "/css/../../secret.txt",
                                 "/%2E%2E%2Fsecret.txt", "/..%2fsecret.txt"}) {
    const auto r = c.Get(path);
    ASSERT_TRUE(r) << path;
    EXPECT_GE(r->status, 400) << path;
    EXPECT_EQ(r->body.find("do not serve"), std::string::npos) << path;
  }
  expect_error(c.Get("/missing.html"), 404, "not_found");
}

TEST(HttpServer, WritesNeedTheTokenWhenOneIsSet) {
  ServerOptions o = options_in_scratch();
  o.api_token = "s3cret";
  TestServer server(o);
  auto c = server.client();
  const std::string body = R"({"preset": "sample1", "amplitudes_mm": [1], "freq_hz": "10"})";
  expect_error(c.Post("/api/simulate", body, "application/json"), 401, "unauthorized");
  c.set_bearer_token_auth("wrong");
  expect_error(c.Post("/api/simulate", body, "application/json"), 401, "unauthorized");
  c.set_bearer_token_auth("s3cret");
  EXPECT_EQ(c.Post("/api/simulate", body, "application/json")->status, 200);
  // Reads need none.
  EXPECT_EQ(server.client().Get("/api/health")->status, 200);
}

TEST(HttpServer, RefusesToListenOffLoopbackWithoutAToken) {
  ServerOptions o = options_in_scratch();
  o.host = "0.0.0.0";
  o.port = 0;
  o.web_root = std::filesystem::path(HEM_SOURCE_DIR) / "web";
  EXPECT_THROW(HttpServer{o}, InvalidInput);
  o.web_root = "/nonexistent/web";
  o.host = "127.0.0.1";
  EXPECT_THROW(HttpServer{o}, InvalidInput);
  EXPECT_TRUE(is_loopback_host("127.0.0.1"));
  EXPECT_TRUE(is_loopback_host("127.1.2.3"));
  EXPECT_TRUE(is_loopback_host("localhost"));
  EXPECT_FALSE(is_loopback_host("0.0.0.0"));
  EXPECT_FALSE(is_loopback_host("192.168.1.10"));
}

}  // namespace
}  // namespace hem::server
