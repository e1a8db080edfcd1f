// The diagnosis over REST on a real server and database file: POST diagnose answers 202 with a
// job, the job reports progress and ends with the report, which is stored with the sample; the
// residual plots are SVG; the extended model can be adopted; bad requests are 4xx and store
// nothing.

#include <chrono>
#include <cstdlib>
#include <thread>

#include "hem_test.hpp"
#include "http_test_server.hpp"
#include "xpath_values.hpp"

namespace hem::server {
namespace {

using nlohmann::json;
using test::json_of;
using test::options_at;
using test::TestServer;

// A rig sample of sample 1 with a drive-point mass of 0.04 kg hidden in it.
long long rig_sample(httplib::Client& c) {
  const json body = {{"preset", "sample1"},
                     {"noise", 0.01},
                     {"seed", 41},
                     {"effects", {{"drive_point_mass", {{"mr_kg", 0.04}}}}}};
  const auto r = c.Post("/api/rig", body.dump(), "application/json");
  if (!r || r->status != 201) throw std::runtime_error("rig failed");
  return json_of(r)["sample"]["id"].get<long long>();
}

// Polls the job until it ends; while it runs (on every core of the thread pool), the server
// still answers GET /api/health.
json wait_for(httplib::Client& c, const std::string& location) {
  for (int i = 0; i < 1200; ++i) {
    const json job = json_of(c.Get(location));
    if (job["status"] == "done" || job["status"] == "failed") return job;
    if (job["status"] == "running") {
      const auto health = c.Get("/api/health");
      EXPECT_TRUE(health && health->status == 200) << "GET /api/health during the job";
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  throw std::runtime_error("the job did not finish in 120 s");
}

TEST(HttpDiagnose, JobEndsWithTheStoredReport) {
  const auto database = test::scratch_dir() / "hem.sqlite";
  long long diagnosis_id = 0, sample = 0;
  std::string job_location;
  {
    TestServer server(options_at(database));
    auto c = server.client();
    sample = rig_sample(c);
    const std::string base = "/api/samples/" + std::to_string(sample);
    const json request = {{"candidates", {"drive_point_mass", "force_sensor_lag"}},
                          {"pairs", false}};
    const auto r = c.Post(base + "/diagnose", request.dump(), "application/json");
    ASSERT_TRUE(r);
    ASSERT_EQ(r->status, 202) << r->body;
    const json job = json_of(r)["job"];
    EXPECT_EQ(job["sample_id"], sample);
    EXPECT_TRUE(job["status"] == "queued" || job["status"] == "running");
    const std::string location = r->get_header_value("Location");
    EXPECT_EQ(location, "/api/jobs/" + job["id"].get<std::string>());
    job_location = location;
    const json done = wait_for(c, location);
    ASSERT_EQ(done["status"], "done") << done.dump();
    EXPECT_DOUBLE_EQ(done["progress"].get<double>(), 1.0);
    const json& report = done["result"];
    EXPECT_EQ(report["cause"], "drive_point_mass");
    EXPECT_GT(report["gain"].get<double>(), 10);
    EXPECT_NEAR(report["extended"]["params"]["effects"]["drive_point_mass"]["mr_kg"].get<double>(),
                0.04, 0.008);
    diagnosis_id = done["diagnosis_id"].get<long long>();
    EXPECT_EQ(report["diagnosis_id"], diagnosis_id);

    // Stored with the sample, and plotted before and after.
    const json list = json_of(c.Get(base + "/diagnoses"));
    ASSERT_EQ(list["diagnoses"].size(), 1u);
    EXPECT_EQ(list["diagnoses"][0]["cause"], "drive_point_mass");
    for (const char* property : {"k", "k2"}) {
      const auto svg =
          c.Get("/api/diagnoses/" + std::to_string(diagnosis_id) + "/plots/" + property + ".svg");
      ASSERT_EQ(svg->status, 200);
      EXPECT_EQ(svg->get_header_value("Content-Type"), "image/svg+xml");
      EXPECT_TRUE(test::is_well_formed_xml(svg->body));
      EXPECT_NE(svg->body.find("0.05 mm before"), std::string::npos);
      EXPECT_NE(svg->body.find("1 mm after"), std::string::npos);
      // Each finding located in the property is a band on its plot, labelled as listed.
      std::size_t located = 0;
      for (const auto& f : report["findings"])
        located += f["property"] == property && f.contains("lo_hz") && f.contains("hi_hz");
      EXPECT_EQ(test::xml_xpath(svg->body, "count(//*[local-name()='g'][@class='span'])"),
                std::to_string(located))
          << property;
    }
    ASSERT_FALSE(report["findings"].empty());
    // The sample's report shows this diagnosis: its cause and the same plots.
    const auto sample_report = c.Get(base + "/report.html");
    ASSERT_EQ(sample_report->status, 200);
    const std::string diagnosed =
        test::xml_xpath(sample_report->body, "string(//section[@id='diagnosis'])");
    EXPECT_NE(diagnosed.find("Cause: drive-point mass (drive_point_mass)"), std::string::npos);
    EXPECT_NE(diagnosed.find("F1 \u2014 " + report["findings"][0]["text"].get<std::string>()),
              std::string::npos)
        << diagnosed;

    // Adopting the extended model: the sample's plots overlay it from then on.
    const json adopt = {{"params", report["extended"]["params"]}, {"source", "diagnosis"}};
    const auto adopted = c.Post(base + "/models", adopt.dump(), "application/json");
    ASSERT_EQ(adopted->status, 201) << adopted->body;
    EXPECT_EQ(json_of(adopted)["model"]["label"], "diagnosis");
    const json models = json_of(c.Get(base + "/models"));
    ASSERT_EQ(models["models"].size(), 1u);
    EXPECT_NE(c.Get(base + "/plots/k.svg")->body.find("model 0.05 mm"), std::string::npos);
    // A model with a nonlinear effect is drawn too (by the harmonic balance).
    json air = report["extended"]["params"];
    air["effects"] = {{"entrained_air", {{"V0_m3", 2e-5}}}};
    ASSERT_EQ(c.Post(base + "/models", json{{"params", air}}.dump(), "application/json")->status,
              201);
    EXPECT_NE(c.Get(base + "/plots/k.svg")->body.find("model 1 mm"), std::string::npos);
    EXPECT_EQ(models["models"][0]["params"]["effects"]["drive_point_mass"],
              report["extended"]["params"]["effects"]["drive_point_mass"]);
  }
  // A restart on the same file reads the diagnosis back unchanged.
  TestServer again(options_at(database));
  auto c = again.client();
  const json stored = json_of(c.Get("/api/diagnoses/" + std::to_string(diagnosis_id)));
  EXPECT_EQ(stored["cause"], "drive_point_mass");
  EXPECT_EQ(stored["sample_id"], sample);
  // And the job, which is a record too: done, with its diagnosis.
  const json job = json_of(c.Get(job_location));
  EXPECT_EQ(job["status"], "done");
  EXPECT_EQ(job["diagnosis_id"], diagnosis_id);
  EXPECT_EQ(job["result"]["cause"], "drive_point_mass");
}

// Several rubber-only parts (rubber_sample_ids): their spread is the part-to-part scatter the
// report states, and the mount is compared with their mean.
TEST(HttpDiagnose, SeveralRubberPartsGiveThePartToPartScatter) {
  TestServer server(options_at(test::scratch_dir() / "hem.sqlite"));
  auto c = server.client();
  // Sample 1 without a hidden effect: the rig's artefacts act on the rubber parts as well.
  const auto plain =
      c.Post("/api/rig", R"({"preset": "sample1", "noise": 0.01, "seed": 42})", "application/json");
  ASSERT_EQ(plain->status, 201) << plain->body;
  const long long sample = json_of(plain)["sample"]["id"].get<long long>();
  json rubber, mount;
  const json presets = json_of(c.Get("/api/presets"));
  for (const auto& p : presets["presets"]) {
    if (p["name"] == "rubber") rubber = p["params"];
    if (p["name"] == "inertia-track-216") mount = p["params"];
  }
  ASSERT_TRUE(rubber.is_object());
  std::vector<long long> rubbers;
  for (const double scale : {0.98, 1.02}) {
    json params = rubber;
    params["kr_n_per_m"] = params["kr_n_per_m"].get<double>() * scale;
    const json body = {{"params", params}, {"noise", 0.01}, {"seed", 7}, {"protocol", "case2"}};
    const auto r = c.Post("/api/rig", body.dump(), "application/json");
    ASSERT_EQ(r->status, 201) << r->body;
    rubbers.push_back(json_of(r)["sample"]["id"].get<long long>());
  }
  const json request = {
      {"rubber_sample_ids", rubbers}, {"candidates", {"drive_point_mass"}}, {"pairs", false}};
  const auto r = c.Post("/api/samples/" + std::to_string(sample) + "/diagnose", request.dump(),
                        "application/json");
  ASSERT_EQ(r->status, 202) << r->body;
  const json done = wait_for(c, r->get_header_value("Location"));
  ASSERT_EQ(done["status"], "done") << done.dump();
  EXPECT_EQ(done["result"]["cause"], "none");
  const json& part = done["result"]["extended"]["rubber_part"];
  EXPECT_NEAR(part["part_scatter"].get<double>(), 0.02, 0.003);
  // The parts' geometric mean is the rubber preset's kr (sqrt(0.98 x 1.02) = 0.9998).
  EXPECT_NEAR(part["kr_ratio"].get<double>(),
              mount["kr_n_per_m"].get<double>() / rubber["kr_n_per_m"].get<double>(), 0.003);
  bool said = false;
  for (const auto& note : done["result"]["notes"])
    said = said || test::contains(note.get<std::string>(), "estimated from 2 rubber parts");
  EXPECT_TRUE(said) << done["result"]["notes"].dump();
}

TEST(HttpDiagnose, BadRequestsAreAnsweredAtOnceAndStoreNothing) {
  TestServer server(options_at(test::scratch_dir() / "hem.sqlite"));
  auto c = server.client();
  const long long sample = rig_sample(c);
  const std::string path = "/api/samples/" + std::to_string(sample) + "/diagnose";
  EXPECT_EQ(c.Post("/api/samples/999/diagnose", "", "application/json")->status, 404);
  auto r = c.Post(path, R"({"candidates": ["gremlins"]})", "application/json");
  EXPECT_EQ(r->status, 400);
  EXPECT_NE(r->body.find("gremlins"), std::string::npos);
  EXPECT_EQ(c.Post(path, R"({"candidates": "decoupler"})", "application/json")->status, 400);
  EXPECT_EQ(c.Post(path, R"({"hurry": true})", "application/json")->status, 400);
  EXPECT_EQ(c.Post(path, "{not json", "application/json")->status, 400);
  EXPECT_EQ(c.Post(path, R"({"rubber_sample_id": 999})", "application/json")->status, 404);
  for (const char* body :
       {R"({"part_scatter": -0.01})", R"({"part_scatter": 0.9})", R"({"part_scatter": "3 %"})"}) {
    r = c.Post(path, body, "application/json");
    EXPECT_EQ(r->status, 400) << body;
    EXPECT_NE(r->body.find("part_scatter"), std::string::npos) << r->body;
  }
  for (const char* body : {R"({"rubber_sample_ids": [1.5]})", R"({"rubber_sample_ids": "7"})",
                           R"({"rubber_sample_id": 1, "rubber_sample_ids": [1]})"}) {
    r = c.Post(path, body, "application/json");
    EXPECT_EQ(r->status, 400) << body;
    EXPECT_NE(r->body.find("rubber_sample_id"), std::string::npos) << r->body;
  }
  EXPECT_EQ(c.Post(path, R"({"rubber_sample_ids": [999]})", "application/json")->status, 404);
  // A sample without dwells.
  const auto empty = c.Post("/api/samples",
                            R"({"name": "empty", "kind": "inertia_track", "Ai_m2": 1e-4,
                                "li_m": 0.2, "di_m": 0.01, "rho_kg_per_m3": 1000,
                                "mu_pa_s": 0.001})",
                            "application/json");
  ASSERT_EQ(empty->status, 201) << empty->body;
  const auto empty_id = json_of(empty)["id"].get<long long>();
  r = c.Post("/api/samples/" + std::to_string(empty_id) + "/diagnose", "", "application/json");
  EXPECT_EQ(r->status, 400);
  EXPECT_NE(r->body.find("no dwells"), std::string::npos);
  EXPECT_EQ(c.Get("/api/jobs/j999")->status, 404);
  EXPECT_EQ(c.Get("/api/diagnoses/999")->status, 404);
  EXPECT_EQ(c.Get("/api/diagnoses/999/plots/k.svg")->status, 404);
  EXPECT_EQ(
      json_of(c.Get("/api/samples/" + std::to_string(sample) + "/diagnoses"))["diagnoses"].size(),
      0u);
  // Adopting a model that is not a valid parameter set.
  r = c.Post("/api/samples/" + std::to_string(sample) + "/models",
             R"({"params": {"format": "hem-params v1", "kr_n_per_m": -5}})", "application/json");
  EXPECT_EQ(r->status, 400);
  EXPECT_EQ(c.Post("/api/samples/" + std::to_string(sample) + "/models", R"({"source": "x"})",
                   "application/json")
                ->status,
            400);
  EXPECT_EQ(json_of(c.Get("/api/samples/" + std::to_string(sample) + "/models"))["models"].size(),
            0u);
}

TEST(HttpIdentify, DataThePimCannotTakeAre422AndIdentificationsAreListed) {
  TestServer server(options_at(test::scratch_dir() / "hem.sqlite"));
  auto c = server.client();
  // The rubber-only mount has no fluid resonance, so no fixed point Q.
  const json rubber = json_of(
      c.Post("/api/rig", R"({"preset": "rubber", "protocol": "case2"})", "application/json"));
  const auto rubber_id = rubber["sample"]["id"].get<long long>();
  auto r =
      c.Post("/api/samples/" + std::to_string(rubber_id) + "/identify", "", "application/json");
  EXPECT_EQ(r->status, 422) << r->body;
  EXPECT_EQ(json_of(r)["error"]["code"], "not_identifiable");
  EXPECT_EQ(json_of(c.Get("/api/samples/" + std::to_string(rubber_id) +
                          "/identifications"))["identifications"]
                .size(),
            0u);
  const long long sample = rig_sample(c);
  const std::string base = "/api/samples/" + std::to_string(sample);
  r = c.Post(base + "/identify", R"({"global_fit": false})", "application/json");
  ASSERT_EQ(r->status, 201) << r->body;
  const json list = json_of(c.Get(base + "/identifications"));
  ASSERT_EQ(list["identifications"].size(), 1u);
  EXPECT_EQ(list["identifications"][0]["identification_id"], json_of(r)["identification_id"]);
  EXPECT_NEAR(list["identifications"][0]["fn_hz"].get<double>(), 16.5, 0.2);
  EXPECT_EQ(c.Get("/api/samples/999/identifications")->status, 404);
}

}  // namespace
}  // namespace hem::server
