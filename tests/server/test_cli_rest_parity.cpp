// The command line and the REST API are two faces of one service (server/src/services): the same
// file, with repeated points (two samples of one configuration measured on the same plan), gives
// identical numbers both ways for identify, fixed points, simulate and diagnose.

#include <httplib.h>

#include <chrono>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include <unistd.h>

#include "hem/io/frf_csv.hpp"
#include "hem/measurement/rig.hpp"
#include "hem/measurement/signal.hpp"
#include "hem/model/presets.hpp"
#include "hem_server/params_json.hpp"
#include "http_test_server.hpp"

namespace hem {
namespace {

using nlohmann::json;
using test::json_of;
using test::run_hem;

struct Fixture {
  std::filesystem::path data, geometry;
  json geometry_json;
  std::size_t points = 0;
};

// Two seeds of the paper's Table 3 on sample 1, in one hem-frf file: every (amplitude,
// frequency) twice, which identify and diagnose average and fixed points take as they are.
Fixture write_fixture(const std::filesystem::path& dir) {
  Fixture f;
  std::vector<FrfPoint> points;
  for (const std::uint64_t seed : {11, 12}) {
    RigOptions options;
    options.noise_rel = 0.01;
    options.seed = seed;
    const auto run = run_rig(preset("sample1").params, protocol("paper-table3"), options);
    for (auto& p : estimate_frf(run.dwells))
      points.push_back(std::move(p));
  }
  f.points = points.size();
  f.data = dir / "repeated.csv";
  {
    std::ofstream out(f.data, std::ios::binary);
    FrfCsvOptions options;
    options.uncertainty_columns = true;
    write_frf_csv(out, points, options);
  }
  const json all = server::params_to_json(preset("sample1").params);
  f.geometry_json = json::object();
  for (const char* key : {"Ai_m2", "li_m", "di_m", "rho_kg_per_m3", "mu_pa_s"})
    f.geometry_json[key] = all[key];
  json file = f.geometry_json;
  file["format"] = "hem-params v1";
  f.geometry = dir / "geometry.json";
  test::write_file(f.geometry, file.dump());
  return f;
}

long long upload(httplib::Client& c, const Fixture& f) {
  json sample = f.geometry_json;
  sample["name"] = "repeated";
  sample["kind"] = "inertia_track";
  const auto created = c.Post("/api/samples", sample.dump(), "application/json");
  if (!created || created->status != 201) throw std::runtime_error("sample not created");
  const long long id = json_of(created)["id"].get<long long>();
  const auto run = c.Post("/api/samples/" + std::to_string(id) + "/runs?file_name=repeated.csv",
                          test::read_file(f.data), "text/csv");
  if (!run || run->status != 201) throw std::runtime_error("run not uploaded: " + run->body);
  return id;
}

json wait_for(httplib::Client& c, const std::string& location) {
  for (int i = 0; i < 1200; ++i) {
    const json job = json_of(c.Get(location));
    if (job["status"] == "done" || job["status"] == "failed") return job;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  throw std::runtime_error("the job did not finish in 60 s");
}

// The report without its wall-clock times, which differ from run to run.
json without_timings(json j) {
  if (j.is_object()) {
    j.erase("seconds");
    for (auto& [key, value] : j.items())
      value = without_timings(value);
  } else if (j.is_array()) {
    for (auto& value : j)
      value = without_timings(value);
  }
  return j;
}

class CliRestParity : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // ctest runs each test of the suite as a process of its own, in parallel: one folder each.
    dir_ = new std::filesystem::path(std::filesystem::path(HEM_TEST_TMP_DIR) /
                                     ("CliRestParity." + std::to_string(::getpid())));
    std::filesystem::remove_all(*dir_);
    std::filesystem::create_directories(*dir_);
    fixture_ = new Fixture(write_fixture(*dir_));
  }
  static void TearDownTestSuite() {
    std::filesystem::remove_all(*dir_);
    delete fixture_;
    delete dir_;
  }
  static std::filesystem::path* dir_;
  static Fixture* fixture_;
};
std::filesystem::path* CliRestParity::dir_ = nullptr;
Fixture* CliRestParity::fixture_ = nullptr;

TEST_F(CliRestParity, IdentifyGivesTheSameNumbers) {
  const Fixture& f = *fixture_;
  const auto cli =
      run_hem("identify " + f.data.string() + " --geometry " + f.geometry.string() + " --json");
  ASSERT_EQ(cli.exit_code, 0) << cli.err;
  // The repeated points were averaged: half as many as in the file.
  EXPECT_TRUE(test::contains(cli.err, std::to_string(f.points / 2) + " points"));
  const json from_cli = json::parse(cli.out);

  test::TestServer server(test::options_at(test::scratch_dir() / "hem.sqlite"));
  auto c = server.client();
  const long long id = upload(c, f);
  const auto r =
      c.Post("/api/samples/" + std::to_string(id) + "/identify", "{}", "application/json");
  ASSERT_EQ(r->status, 201) << r->body;
  const json from_rest = json_of(r);
  for (const char* key : {"fn_hz", "Ku_n_per_m5", "Ap_m2", "kr_n_per_m", "br_ns_per_m",
                          "k_inf_n_per_m", "Df", "li_equivalent_m"}) {
    ASSERT_TRUE(from_cli.contains(key)) << key;
    EXPECT_EQ(from_rest[key], from_cli[key]) << key;
    EXPECT_EQ(from_rest["uncertainty"][key], from_cli["uncertainty"][key]) << key;
  }
  EXPECT_EQ(from_rest["pim"], from_cli["pim"]);
  EXPECT_EQ(from_rest["global_fit"], from_cli["global_fit"]);
  EXPECT_EQ(from_rest["source"], from_cli["source"]);
  // A number in the paper's range, so that the comparison is of a real identification.
  EXPECT_NEAR(from_cli["fn_hz"].get<double>(), 16.5, 0.5);
  // The units named and the texts a person reads, the same both ways; `hem identify` without
  // --json prints those texts.
  EXPECT_EQ(from_rest["units"], from_cli["units"]);
  EXPECT_EQ(from_rest["display"], from_cli["display"]);
  EXPECT_EQ(from_cli["units"]["Ku_n_per_m5"], "N/m⁵");
  EXPECT_EQ(from_cli["display"]["fn_hz"].get<std::string>().rfind("fn = 16.", 0), 0u);
  EXPECT_TRUE(test::contains(from_cli["display"]["Ku_n_per_m5"].get<std::string>(), " GN/m⁵"));
  const auto summary =
      run_hem("identify " + f.data.string() + " --geometry " + f.geometry.string());
  ASSERT_EQ(summary.exit_code, 0) << summary.err;
  for (const auto& [key, text] : from_rest["display"].items())
    EXPECT_TRUE(test::contains(summary.out, "  " + text.get<std::string>() + "\n")) << key;
}

TEST_F(CliRestParity, FixedPointsGiveTheSameNumbers) {
  const Fixture& f = *fixture_;
  const auto cli = run_hem("fixed-points " + f.data.string() + " --json");
  ASSERT_EQ(cli.exit_code, 0) << cli.err;
  const json from_cli = json::parse(cli.out);
  test::TestServer server(test::options_at(test::scratch_dir() / "hem.sqlite"));
  auto c = server.client();
  const long long id = upload(c, f);
  const json from_rest = json_of(c.Get("/api/samples/" + std::to_string(id) + "/fixed-points"));
  for (const char* label : {"P", "Q", "R", "S", "T", "amplitudes_mm", "message", "lo_hz"})
    EXPECT_EQ(from_rest[label], from_cli[label]) << label;
  ASSERT_FALSE(from_cli["Q"].empty());
}

// Every number of the CSV against the JSON. The same K* both ways; hem-frf writes the SI value's
// shortest digits with the exponent shifted to N/mm, JSON divides by 1000: one ulp apart at most.
void expect_same_points(const std::string& csv, const json& points) {
  const auto rows = test::parse_csv_text(csv);
  ASSERT_EQ(rows.size(), points.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    for (const char* key : {"amplitude_mm", "frequency_hz", "k_n_per_mm", "k2_n_per_mm"}) {
      EXPECT_TRUE(test::near_rel(rows[i].at(key), points[i][key].get<double>(), 3e-16))
          << i << ' ' << key;
    }
  }
}

TEST_F(CliRestParity, SimulateGivesTheSameNumbersInBothDomains) {
  test::TestServer server(test::options_at(test::scratch_dir() / "hem.sqlite"));
  auto c = server.client();
  for (const std::string method : {"equivalent-linear", "time-domain"}) {
    const auto cli = run_hem(
        "simulate --preset sample1 --amplitude-mm 0.4,1 --freq-hz 10:22:4 --method " + method);
    ASSERT_EQ(cli.exit_code, 0) << cli.err;
    const json body = {{"preset", "sample1"},
                       {"amplitudes_mm", {0.4, 1.0}},
                       {"freq_hz", "10:22:4"},
                       {"method", method}};
    const auto r = c.Post("/api/simulate", body.dump(), "application/json");
    ASSERT_EQ(r->status, 200) << r->body;
    expect_same_points(cli.out, json_of(r)["points"]);
  }
}

// A decoupler has no closed form: the default (frequency-domain) method takes it through the
// harmonic balance on both faces, as it takes any params file the diagnosis writes.
TEST_F(CliRestParity, SimulateTakesEveryTermInTheFrequencyDomain) {
  const auto cli =
      run_hem("simulate --preset track-decoupler --amplitude-mm 0.05,1.0 --freq-hz 60:200:20");
  ASSERT_EQ(cli.exit_code, 0) << cli.err;
  test::TestServer server(test::options_at(test::scratch_dir() / "hem.sqlite"));
  auto c = server.client();
  const json body = {
      {"preset", "track-decoupler"}, {"amplitudes_mm", {0.05, 1.0}}, {"freq_hz", "60:200:20"}};
  const auto r = c.Post("/api/simulate", body.dump(), "application/json");
  ASSERT_EQ(r->status, 200) << r->body;
  expect_same_points(cli.out, json_of(r)["points"]);
  // The membrane's cage makes the two amplitudes differ: at 1 mm the membrane is seated, at
  // 0.05 mm it is free (a linear model would give one curve).
  const auto rows = test::parse_csv_text(cli.out);
  ASSERT_EQ(rows.size(), 16u);
  EXPECT_GT(std::abs(rows[3].at("k_n_per_mm") / rows[11].at("k_n_per_mm") - 1), 1e-3);
}

TEST_F(CliRestParity, DiagnoseGivesTheSameReport) {
  const Fixture& f = *fixture_;
  const auto cli = run_hem("diagnose " + f.data.string() + " --geometry " + f.geometry.string() +
                           " --candidates drive_point_mass,force_sensor_lag --no-pairs --json");
  ASSERT_EQ(cli.exit_code, 0) << cli.err;
  const json from_cli = json::parse(cli.out);
  test::TestServer server(test::options_at(test::scratch_dir() / "hem.sqlite"));
  auto c = server.client();
  const long long id = upload(c, f);
  const json request = {{"candidates", {"drive_point_mass", "force_sensor_lag"}}, {"pairs", false}};
  const auto r = c.Post("/api/samples/" + std::to_string(id) + "/diagnose", request.dump(),
                        "application/json");
  ASSERT_EQ(r->status, 202) << r->body;
  const json job = wait_for(c, r->get_header_value("Location"));
  ASSERT_EQ(job["status"], "done") << job.dump();
  const json from_rest = without_timings(job["result"]);
  const json cli_report = without_timings(from_cli);
  EXPECT_EQ(from_rest["cause"], cli_report["cause"]);
  EXPECT_EQ(from_rest["gain"], cli_report["gain"]);
  EXPECT_EQ(from_rest["baseline"], cli_report["baseline"]);
  EXPECT_EQ(from_rest["ranking"], cli_report["ranking"]);
  EXPECT_EQ(from_rest["series"], cli_report["series"]);
  // The texts for people, in display units, the same both ways.
  for (const char* key : {"summary", "findings", "notes", "detection_limits", "plan_advice"})
    EXPECT_EQ(from_rest[key], cli_report[key]) << key;
  // No effect was hidden in these data.
  EXPECT_EQ(from_cli["cause"], "none");
}

}  // namespace
}  // namespace hem
