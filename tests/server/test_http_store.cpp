// The stored-data API over loopback against a real SQLite file: samples, uploads, FRF, fixed
// points, plots, the rig; a restart reads everything back; bad requests store nothing; many
// clients at once.

#include <httplib.h>

#include <atomic>
#include <iostream>
#include <map>
#include <set>
#include <thread>

#include "hem/model/presets.hpp"
#include "http_test_server.hpp"

namespace hem::server {
namespace {

using test::json_of;
using test::options_at;
using test::TestServer;

void expect_api_error_shape(const std::string& body) {
  const auto parsed = nlohmann::json::parse(body);
  EXPECT_TRUE(parsed["error"]["code"].is_string()) << body;
  EXPECT_TRUE(parsed["error"]["message"].is_string()) << body;
}

long long create_sample(httplib::Client& c, const std::string& name) {
  const nlohmann::json body = {{"name", name},
                               {"kind", "inertia_track"},
                               {"Ai_m2", 5.69e-5},
                               {"li_m", 0.21659},
                               {"notes", "from a test"}};
  const auto r = c.Post("/api/samples", body.dump(), "application/json");
  EXPECT_TRUE(r && r->status == 201) << (r ? r->body : "no response");
  return json_of(r)["id"].get<long long>();
}

std::string rig_csv(const std::string& extra = "") {
  const auto r = test::run_hem(
      "rig --preset sample1 --protocol custom --amplitude-mm 0.4,1 "
      "--freq-hz 10:22:2 --noise 0.01 --seed 5" +
      extra);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return r.out;
}

TEST(HttpStore, UploadReadBackAndRestart) {
  const auto dir = test::scratch_dir();
  const auto database = dir / "hem.sqlite";
  const std::string csv = rig_csv();
  test::write_file(dir / "run.csv", csv);
  const auto cli = test::run_hem("frf " + (dir / "run.csv").string());
  ASSERT_EQ(cli.exit_code, 0) << cli.err;
  const auto cli_points = test::parse_csv_text(cli.out);

  nlohmann::json sample, runs, frf, fixed, svg_ok;
  std::string plot;
  long long id = 0;
  {
    TestServer server(options_at(database));
    auto c = server.client();
    id = create_sample(c, "track 216 #1");
    const auto upload =
        c.Post("/api/samples/" + std::to_string(id) + "/runs?file_name=run.csv&protocol=custom",
               csv, "text/csv");
    ASSERT_TRUE(upload);
    ASSERT_EQ(upload->status, 201) << upload->body;
    EXPECT_EQ(json_of(upload)["dwell_count"], 14);
    EXPECT_EQ(json_of(upload)["file_name"], "run.csv");
    EXPECT_EQ(json_of(upload)["format"], "hem-timeseries v1");
    sample = json_of(c.Get("/api/samples/" + std::to_string(id)));
    frf = json_of(c.Get("/api/samples/" + std::to_string(id) + "/frf"));
    fixed = json_of(c.Get("/api/samples/" + std::to_string(id) + "/fixed-points"));
    runs = json_of(c.Get("/api/samples/" + std::to_string(id) + "/runs"));
    const auto p = c.Get("/api/samples/" + std::to_string(id) + "/plots/k.svg");
    ASSERT_TRUE(p);
    EXPECT_EQ(p->status, 200);
    EXPECT_EQ(p->get_header_value("Content-Type"), "image/svg+xml");
    plot = p->body;
    // The FRF equals `hem frf` on the same file.
    ASSERT_EQ(frf["points"].size(), cli_points.size());
    for (std::size_t i = 0; i < cli_points.size(); ++i) {
      EXPECT_DOUBLE_EQ(frf["points"][i]["k_n_per_mm"].get<double>(),
                       cli_points[i].at("k_n_per_mm"));
      EXPECT_DOUBLE_EQ(frf["points"][i]["k2_n_per_mm"].get<double>(),
                       cli_points[i].at("k2_n_per_mm"));
    }
    ASSERT_FALSE(fixed["Q"].empty());
    EXPECT_NEAR(fixed["Q"][0]["frequency_hz"].get<double>(), 16.5, 1.0);
    // The stored signals come back exactly.
    const auto run = json_of(c.Get(
        "/api/runs/" + std::to_string(runs["runs"][0]["id"].get<long long>()) + "?signals=1"));
    EXPECT_EQ(run["dwells"][0]["force_n"].size(), 1024u);
  }
  // A new server on the same file sees the same data.
  TestServer server(options_at(database));
  auto c = server.client();
  EXPECT_EQ(json_of(c.Get("/api/samples/" + std::to_string(id))), sample);
  EXPECT_EQ(json_of(c.Get("/api/samples/" + std::to_string(id) + "/frf")), frf);
  EXPECT_EQ(json_of(c.Get("/api/samples/" + std::to_string(id) + "/fixed-points")), fixed);
  EXPECT_EQ(json_of(c.Get("/api/samples/" + std::to_string(id) + "/runs")), runs);
  EXPECT_EQ(c.Get("/api/samples/" + std::to_string(id) + "/plots/k.svg")->body, plot);
  const auto list = json_of(c.Get("/api/samples"))["samples"];
  ASSERT_EQ(list.size(), 1u);
  EXPECT_EQ(list[0]["run_count"], 1);
}

TEST(HttpStore, SamplesPatchAndDelete) {
  TestServer server(options_at(test::scratch_dir() / "hem.sqlite"));
  auto c = server.client();
  const std::string name = "Robert'); DROP TABLE samples;--";
  const long long id = create_sample(c, name);
  EXPECT_EQ(json_of(c.Get("/api/samples/" + std::to_string(id)))["name"], name);  // verbatim
  const auto patched = c.Patch("/api/samples/" + std::to_string(id),
                               R"({"notes": "re-tested", "li_m": null, "Ku_n_per_m5": 3.86e10})",
                               "application/json");
  ASSERT_EQ(patched->status, 200) << patched->body;
  const auto s = json_of(patched);
  EXPECT_EQ(s["notes"], "re-tested");
  EXPECT_FALSE(s["geometry"].contains("li_m"));
  EXPECT_EQ(s["geometry"]["Ku_n_per_m5"], 3.86e10);
  EXPECT_EQ(s["name"], name);
  EXPECT_EQ(c.Delete("/api/samples/" + std::to_string(id))->status, 204);
  EXPECT_EQ(c.Get("/api/samples/" + std::to_string(id))->status, 404);
  EXPECT_EQ(json_of(c.Get("/api/samples"))["samples"].size(), 0u);
}

TEST(HttpStore, BadRequestsStoreNothing) {
  TestServer server(options_at(test::scratch_dir() / "hem.sqlite"));
  auto c = server.client();
  const long long id = create_sample(c, "s");
  const std::string runs = "/api/samples/" + std::to_string(id) + "/runs";
  // Malformed CSV: a text in a number on line 6 of the upload.
  std::string bad = rig_csv();
  const auto at = bad.find('\n', bad.find("amplitude_mm,"));
  const auto line_end = bad.find('\n', bad.find('\n', at + 1) + 1);
  bad.replace(line_end + 1, bad.find(',', line_end + 1) - line_end - 1, "zero.four");
  const auto r = c.Post(runs, bad, "text/csv");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 400) << r->body;
  EXPECT_NE(r->body.find("column 1 (amplitude_mm)"), std::string::npos) << r->body;
  EXPECT_EQ(json_of(c.Get(runs))["runs"].size(), 0u);
  // Wrong content type; a JSON body is the form of several files, and this is none.
  EXPECT_EQ(c.Post(runs, rig_csv(), "text/plain")->status, 415);
  EXPECT_EQ(c.Post(runs, rig_csv(), "application/json")->status, 400);
  EXPECT_EQ(json_of(c.Get(runs))["runs"].size(), 0u);
  // Unknown ids.
  EXPECT_EQ(c.Get("/api/samples/999")->status, 404);
  EXPECT_EQ(c.Post("/api/samples/999/runs", rig_csv(), "text/csv")->status, 404);
  EXPECT_EQ(c.Get("/api/runs/999")->status, 404);
  EXPECT_EQ(c.Get("/api/samples/999/plots/K.svg")->status, 404);
  // Invalid JSON, unknown keys, wrong types, a bad kind.
  EXPECT_EQ(c.Post("/api/samples", "{", "application/json")->status, 400);
  EXPECT_EQ(c.Post("/api/samples", R"({"name": "x", "Ku": 1})", "application/json")->status, 400);
  EXPECT_EQ(c.Post("/api/samples", R"({"name": 3})", "application/json")->status, 400);
  EXPECT_EQ(c.Post("/api/samples", R"({"name": "x", "kind": "hydro"})", "application/json")->status,
            400);
  EXPECT_EQ(c.Post("/api/samples", R"({"kind": "orifice"})", "application/json")->status, 400);
  EXPECT_EQ(json_of(c.Get("/api/samples"))["samples"].size(), 1u);
}

TEST(HttpStore, RigCreatesASampleWithItsRun) {
  TestServer server(options_at(test::scratch_dir() / "hem.sqlite"));
  auto c = server.client();
  const nlohmann::json body = {{"preset", "orifice-144"},
                               {"protocol", "case2"},
                               {"noise", 0.01},
                               {"seed", 3},
                               {"effects", {{"drive_point_mass", {{"mr_kg", 0.03}}}}}};
  const auto r = c.Post("/api/rig", body.dump(), "application/json");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 201) << r->body;
  const auto created = json_of(r);
  EXPECT_EQ(created["sample"]["kind"], "orifice");
  EXPECT_EQ(created["run"]["dwell_count"], 74);
  EXPECT_EQ(created["run"]["source"], "rig");
  const auto truth = nlohmann::json::parse(created["run"]["metadata"]["truth"].get<std::string>());
  EXPECT_EQ(truth["effects"]["drive_point_mass"]["mr_kg"], 0.03);
  const auto id = created["sample"]["id"].get<long long>();
  const auto fixed = json_of(c.Get("/api/samples/" + std::to_string(id) + "/fixed-points"));
  ASSERT_FALSE(fixed["Q"].empty());
  EXPECT_NEAR(fixed["Q"][0]["frequency_hz"].get<double>(), 57.0, 2.0);
  EXPECT_EQ(
      c.Post("/api/rig", R"({"preset": "sample1", "noise": "lots"})", "application/json")->status,
      400);
  EXPECT_EQ(c.Post("/api/rig", R"({"preset": "sample1", "protocol": "case7"})", "application/json")
                ->status,
            400);
}

TEST(HttpStore, IdentifyStoresTheModelAndThePlotsShowIt) {
  TestServer server(options_at(test::scratch_dir() / "hem.sqlite"));
  auto c = server.client();
  const auto created =
      json_of(c.Post("/api/rig", R"({"preset": "sample1", "seed": 4})", "application/json"));
  const std::string sample =
      "/api/samples/" + std::to_string(created["sample"]["id"].get<long long>());
  EXPECT_EQ(json_of(c.Get(sample + "/plots/k.json"))["series"].size(), 6u);  // no model yet
  const auto r = c.Post(sample + "/identify", "", "application/json");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 201) << r->body;
  const auto id = json_of(r);
  const auto& truth = preset("sample1").params;
  EXPECT_NEAR(id["fn_hz"].get<double>(), 16.50, 0.1);
  EXPECT_NEAR(id["Ku_n_per_m5"].get<double>(), truth.Ku_n_per_m5, 0.02 * truth.Ku_n_per_m5);
  EXPECT_NEAR(id["Ap_m2"].get<double>(), truth.Ap_m2, 0.01 * truth.Ap_m2);
  EXPECT_GT(id["uncertainty"]["Ku_n_per_m5"].get<double>(), 0);
  EXPECT_TRUE(id.contains("model_id"));
  // The plots now overlay the identified model on the measured curves.
  const auto plot = json_of(c.Get(sample + "/plots/k.json"));
  ASSERT_EQ(plot["series"].size(), 12u);
  EXPECT_EQ(plot["series"][6]["kind"], "model");
  EXPECT_EQ(c.Post("/api/samples/999/identify", "", "application/json")->status, 404);
  EXPECT_EQ(c.Post(sample + "/identify", R"({"rubber": 3})", "application/json")->status, 400);
  // One amplitude only: no fixed point Q, so no identification, and nothing made up.
  const auto single = json_of(c.Post(
      "/api/rig",
      R"({"preset": "sample1", "protocol": "custom", "amplitudes_mm": [1], "freq_hz": "2:50:2"})",
      "application/json"));
  const auto one = c.Post(
      "/api/samples/" + std::to_string(single["sample"]["id"].get<long long>()) + "/identify", "",
      "application/json");
  EXPECT_GE(one->status, 400) << one->body;
  EXPECT_LT(one->status, 500) << one->body;
  expect_api_error_shape(one->body);
}

TEST(HttpStore, ManyClientsAtOnce) {
  TestServer server(options_at(test::scratch_dir() / "hem.sqlite"));
  auto setup = server.client();
  const long long id = create_sample(setup, "shared");
  // A small hem-frf upload, tagged per request so each can be found once.
  const auto frf_upload = [](int thread, int i) {
    return "# hem-frf v1\n# tag: " + std::to_string(thread) + "-" + std::to_string(i) +
           "\namplitude_mm,frequency_hz,k_n_per_mm,k2_n_per_mm\n0.4,10,200,20\n1,10,210,25\n";
  };
  constexpr int kThreads = 16, kRequests = 200, kUploadEvery = 10;
  std::atomic<int> server_errors{0}, failures{0}, uploads{0};
  std::vector<std::thread> clients;
  for (int t = 0; t < kThreads; ++t) {
    clients.emplace_back([&, t] {
      auto c = server.client();
      for (int i = 0; i < kRequests; ++i) {
        httplib::Result r = i % kUploadEvery == 0
                                ? c.Post("/api/samples/" + std::to_string(id) + "/runs",
                                         frf_upload(t, i), "text/csv")
                            : i % 3 == 0 ? c.Get("/api/samples/" + std::to_string(id) + "/frf")
                            : i % 3 == 1 ? c.Get("/api/samples")
                                         : c.Get("/api/health");
        if (!r) {
          ++failures;
          continue;
        }
        if (r->status >= 500) ++server_errors;
        if (i % kUploadEvery == 0 && r->status == 201) ++uploads;
      }
    });
  }
  for (auto& c : clients)
    c.join();
  EXPECT_EQ(server_errors.load(), 0);
  EXPECT_EQ(failures.load(), 0);
  EXPECT_EQ(uploads.load(), kThreads * kRequests / kUploadEvery);
  const auto runs =
      json_of(setup.Get("/api/samples/" + std::to_string(id) + "/runs?limit=1000"))["runs"];
  ASSERT_EQ(runs.size(), static_cast<std::size_t>(kThreads * kRequests / kUploadEvery));
  std::set<std::string> tags;
  for (const auto& run : runs)
    tags.insert(run["metadata"]["tag"].get<std::string>());
  EXPECT_EQ(tags.size(), runs.size());  // every upload stored exactly once
}

// Release builds only: the demo's 18 rig runs take 125 s under the sanitizers, and the code they
// run (the rig, the store's writes) is covered there by the rig's and the uploads' tests.
#if !HEM_TESTS_SANITIZED
TEST(HttpStore, DemoDataOnFirstStart) {
  ServerOptions o = options_at(test::scratch_dir() / "hem.sqlite");
  o.seed_demo_data = true;
  TestServer server(o);
  // The server answers from its first second: health says the demo data are being made.
  const auto health = json_of(server.client().Get("/api/health"));
  ASSERT_TRUE(health.contains("seeding")) << health.dump();
  EXPECT_EQ(health["seeding"]["total"], 18);
  EXPECT_LT(health["seeding"]["done"].get<int>(), 18);
  test::wait_for_demo_data(server);
  const auto samples = json_of(server.client().Get("/api/samples"))["samples"];
  ASSERT_EQ(samples.size(), 18u);  // Table 2: nine configurations, two samples each
  EXPECT_EQ(samples[0]["name"], "sample 1 (inertia-track-216)");
  EXPECT_EQ(samples[0]["run_count"], 1);
  const auto svg = server.client().Get("/api/samples/1/plots/K.svg");
  EXPECT_EQ(svg->status, 200);
  // The decoupler samples (3-6) come from the presets identified on the paper's numbers: their
  // Case 2 dwells (0.05 and 0.1 mm, 20-200 Hz; the modulus averaged over the two) show the
  // paper's second minimum and peak of K and its mean, within the issue's 4 % and 6 Hz widened
  // by the samples' 2 % scatter and 1 % noise (8 %).
  const auto& measured = test::paper()["measured"];
  for (int id = 3; id <= 6; ++id) {
    SCOPED_TRACE("sample " + std::to_string(id));
    const bool type2 = id <= 4;
    EXPECT_EQ(samples[id - 1]["kind"], type2 ? "track_decoupler" : "track_decoupler_plate");
    std::map<double, std::vector<double>> by_frequency;  // Case 2's moduli
    const auto frf = json_of(server.client().Get("/api/samples/" + std::to_string(id) + "/frf"));
    for (const auto& point : frf["points"]) {
      const double a = point["amplitude_mm"];
      if (a > 0.2) continue;  // Case 1
      by_frequency[point["frequency_hz"].get<double>()].push_back(
          point["modulus_n_per_mm"].get<double>());
    }
    ASSERT_EQ(by_frequency.size(), 37u);                  // 20-200 Hz in 5 Hz steps
    std::pair<double, double> min{1e300, 0}, peak{0, 0};  // (K, f)
    double sum = 0;
    int n = 0;
    for (const auto& [f, moduli] : by_frequency) {
      ASSERT_EQ(moduli.size(), 2u);
      const double k = 0.5 * (moduli[0] + moduli[1]);
      if (f >= 100 && f <= 160 && k < min.first) min = {k, f};
      if (f >= 100 && f <= 200 && k > peak.first) peak = {k, f};
      if (type2 ? f < 160 : f <= 200) {
        sum += k;
        ++n;
      }
    }
    const std::string t = type2 ? "type2" : "type3";
    const auto& paper_min = measured[t + "_second_min_modulus"];
    const auto& paper_peak = measured[t + "_second_peak_modulus"];
    const double paper_mean =
        measured[type2 ? "type2_mean_modulus_below_160hz_n_per_mm" : "type3_mean_modulus_n_per_mm"];
    std::cout << "[ sample " << id << " ] min " << min.first << " N/mm at " << min.second
              << " Hz, peak " << peak.first << " at " << peak.second << ", mean " << sum / n
              << "\n";
    EXPECT_TRUE(test::near_rel(min.first, paper_min["value_n_per_mm"].get<double>(), 0.08));
    EXPECT_NEAR(min.second, paper_min["frequency_hz"].get<double>(), 6.0);
    EXPECT_TRUE(test::near_rel(peak.first, paper_peak["value_n_per_mm"].get<double>(), 0.08));
    EXPECT_NEAR(peak.second, paper_peak["frequency_hz"].get<double>(), 6.0);
    EXPECT_TRUE(test::near_rel(sum / n, paper_mean, 0.08));
  }
}
#endif  // !HEM_TESTS_SANITIZED

}  // namespace
}  // namespace hem::server
