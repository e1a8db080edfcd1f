// Inputs of the attack study (issue 15) against a real server on loopback: geometry outside its
// range is not stored, numbers past the double range are named, error messages never echo a
// large value, time-domain work is budgeted (422 too_costly), and data or parameters the
// methods cannot take are the request's problem (4xx), not the server's (500).

#include <httplib.h>

#include <sstream>

#include "cli_test.hpp"
#include "hem/model/presets.hpp"
#include "hem_server/params_json.hpp"
#include "http_test_server.hpp"

namespace hem::server {
namespace {

using nlohmann::json;
using test::json_of;
using test::options_at;
using test::sample1_with;
using test::TestServer;

// The error's status, code and message.
struct ApiError {
  int status = 0;
  std::string code, message;
};

ApiError error_of(const httplib::Result& r) {
  if (!r) return {-1, "no response", ""};
  const json body = json::parse(r->body);
  return {r->status, body["error"]["code"], body["error"]["message"]};
}

TEST(HttpHardening, GeometryOutsideItsRangeIsNotStored) {
  TestServer server(options_at(test::scratch_dir() / "hem.sqlite"));
  auto c = server.client();
  const auto post = [&](const std::string& body) {
    return error_of(c.Post("/api/samples", body, "application/json"));
  };
  auto e = post(R"({"name": "a", "Ai_m2": -1})");
  EXPECT_EQ(e.status, 400);
  EXPECT_EQ(e.message, "request body: Ai_m2 must be > 0, got -1");
  e = post(R"({"name": "b", "geometry": {"rho_kg_per_m3": 0}})");
  EXPECT_EQ(e.status, 400);
  EXPECT_EQ(e.message, "request body: rho_kg_per_m3 must be > 0, got 0");
  EXPECT_EQ(json_of(c.Get("/api/samples"))["samples"].size(), 0u);
  // A stored sample cannot be patched out of range either.
  const auto created = c.Post("/api/samples", R"({"name": "d", "li_m": 0.2})", "application/json");
  ASSERT_EQ(created->status, 201) << created->body;
  const std::string path = "/api/samples/" + std::to_string(json_of(created)["id"].get<int>());
  e = error_of(c.Patch(path, R"({"di_m": -0.008})", "application/json"));
  EXPECT_EQ(e.status, 400);
  EXPECT_EQ(e.message, "request body: di_m must be > 0, got -0.008");
  EXPECT_EQ(json_of(c.Get(path))["geometry"].dump(), R"({"li_m":0.2})");
}

TEST(HttpHardening, MessagesNeverEchoALargeValue) {
  TestServer server(options_at(test::scratch_dir() / "hem.sqlite"));
  auto c = server.client();
  // A 1.6 MB array as the value of keys of each reader: the message was 0.8 MB (8 MB for 10 MB).
  // (Within the 250,000 values a body may hold, so that the readers see it.)
  const std::string big = json(std::vector<int>(200000, 1234567)).dump();
  ASSERT_GT(big.size(), 1000000u);
  const std::string bodies[] = {
      R"({"preset": "sample1", "freq_hz": "10", "amplitudes_mm": [1], "method": )" + big + "}",
      R"({"preset": "sample1", "freq_hz": "10", "amplitudes_mm": [1, )" + big + "]}",
      R"({"params": {"kr_n_per_m": )" + big + R"(}, "freq_hz": "10", "amplitudes_mm": [1]})",
      R"({"params": {"format": )" + big + R"(}, "freq_hz": "10", "amplitudes_mm": [1]})",
  };
  for (const auto& body : bodies) {
    const auto e = error_of(c.Post("/api/simulate", body, "application/json"));
    EXPECT_EQ(e.status, 400) << e.message.substr(0, 200);
    EXPECT_LT(e.message.size(), 200u) << e.message.substr(0, 200);
    EXPECT_TRUE(test::contains(e.message, "a list of")) << e.message.substr(0, 200);
  }
  const auto e = error_of(
      c.Post("/api/samples", R"({"name": "x", "Ai_m2": )" + big + "}", "application/json"));
  EXPECT_EQ(e.message, "request body: Ai_m2 must be a number, got a list of 200000 items");
}

TEST(HttpHardening, TimeDomainWorkIsBudgeted) {
  TestServer server(options_at(test::scratch_dir() / "hem.sqlite"));
  auto c = server.client();
  // A 10 um track: 3.3e5 steps a period at 10 Hz; 50 dwells were many minutes of one core.
  const json narrow = sample1_with("di_m", 1e-5);
  // Refused on the estimate of the whole request's steps, before any dwell is integrated.
  auto e = error_of(c.Post("/api/simulate",
                           json{{"params", narrow},
                                {"amplitudes_mm", {0.4, 1.0}},
                                {"freq_hz", "2:50:2"},
                                {"method", "time-domain"}}
                               .dump(),
                           "application/json"));
  EXPECT_EQ(e.status, 422);
  EXPECT_EQ(e.code, "too_costly");
  EXPECT_TRUE(test::contains(
      e.message,
      "integration steps; the limit is 2e+08 (fewer points, or method equivalent-linear)"));
  e = error_of(c.Post("/api/rig", json{{"params", narrow}}.dump(), "application/json"));
  EXPECT_EQ(e.status, 422);
  EXPECT_EQ(e.code, "too_costly");
  EXPECT_EQ(json_of(c.Get("/api/samples"))["samples"].size(), 0u);
  // The equivalent-linear model of the same mount is cheap and answers.
  const auto ok =
      c.Post("/api/simulate",
             json{{"params", narrow}, {"amplitudes_mm", {1.0}}, {"freq_hz", "2:50:2"}}.dump(),
             "application/json");
  EXPECT_EQ(ok->status, 200) << ok->body;
}

TEST(HttpHardening, ParametersPastTheDoubleRangeAreTheRequestsProblem) {
  TestServer server(options_at(test::scratch_dir() / "hem.sqlite"));
  auto c = server.client();
  for (const char* method : {"equivalent-linear", "time-domain"}) {
    const auto e = error_of(c.Post("/api/simulate",
                                   json{{"params", sample1_with("rho_kg_per_m3", 1e-310)},
                                        {"amplitudes_mm", {1.0}},
                                        {"freq_hz", "10"},
                                        {"method", method}}
                                       .dump(),
                                   "application/json"));
    EXPECT_EQ(e.status, 400) << method << ": " << e.message;
    EXPECT_TRUE(test::contains(e.message, "outside the range the model can compute")) << method;
  }
}

TEST(HttpHardening, DataThePimCannotTakeIsUnprocessable) {
  TestServer server(options_at(test::scratch_dir() / "hem.sqlite"));
  auto c = server.client();
  const auto created = c.Post("/api/samples",
                              json{{"name", "no loss"},
                                   {"Ai_m2", 5.69e-5},
                                   {"li_m", 0.21659},
                                   {"di_m", 7.98e-3},
                                   {"rho_kg_per_m3", 980},
                                   {"mu_pa_s", 0.02}}
                                  .dump(),
                              "application/json");
  ASSERT_EQ(created->status, 201) << created->body;
  const std::string sample = "/api/samples/" + std::to_string(json_of(created)["id"].get<int>());
  // The model's curves of sample1 with every k' set to -1 N/mm: no hydraulic loss at fn.
  std::string csv;
  {
    const auto r =
        test::run_hem("simulate --preset sample1 --amplitude-mm 0.4,0.6,0.8,1 --freq-hz 2:50:2");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    std::istringstream in(r.out);
    for (std::string line; std::getline(in, line);) {
      if (!line.empty() && line[0] != '#' && line.rfind("amplitude_mm", 0) != 0) {
        std::size_t cut = 0;
        for (int comma = 0; comma < 3; ++comma)
          cut = line.find(',', cut) + 1;
        line = line.substr(0, cut) + "-1";
      } else if (line.rfind("amplitude_mm", 0) == 0) {
        line = "amplitude_mm,frequency_hz,k_n_per_mm,k2_n_per_mm";
      }
      csv += line + "\n";
    }
  }
  const auto upload =
      c.Post(sample + "/runs?file_name=no-loss.csv&protocol=custom", csv, "text/csv");
  ASSERT_EQ(upload->status, 201) << upload->body;
  const auto e = error_of(c.Post(sample + "/identify", "", "application/json"));
  EXPECT_EQ(e.status, 422);
  EXPECT_EQ(e.code, "not_identifiable");
  EXPECT_EQ(e.message, "Df: k' at fn (-1 N/mm) is not above wn br: no hydraulic loss to measure");
}

}  // namespace
}  // namespace hem::server
