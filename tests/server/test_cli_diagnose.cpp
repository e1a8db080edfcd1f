// `hem diagnose` as a user runs it: rig data with a hidden drive-point mass as hem-frf CSV, a
// geometry file; the JSON fields of docs/formats.md; the extended model back into `hem simulate`.

#include <fstream>
#include <set>
#include <string>

#include "hem/identification/model_fit.hpp"
#include "hem/io/frf_csv.hpp"
#include "hem/measurement/rig.hpp"
#include "hem/measurement/signal.hpp"
#include "hem/model/presets.hpp"
#include "hem_server/params_json.hpp"
#include "hem_test.hpp"

namespace hem::server {
namespace {

using nlohmann::json;
using test::run_hem;

struct Files {
  std::string data, geometry;
};

Files write_case(const std::filesystem::path& dir) {
  MountParams truth = preset("inertia-track-216").params;
  truth.effects.drive_point_mass = DrivePointMass{0.04};
  RigOptions options;
  options.noise_rel = 0.01;
  options.seed = 31;
  const auto run = run_rig(truth, protocol("paper-table3"), options);
  Files f{(dir / "data.csv").string(), (dir / "geometry.json").string()};
  std::ofstream out(f.data, std::ios::binary);
  FrfCsvOptions csv;
  csv.uncertainty_columns = true;
  write_frf_csv(out, estimate_frf(run.dwells), csv);
  const json all = params_to_json(truth);
  json g{{"format", "hem-params v1"}};
  for (const char* key : {"Ai_m2", "li_m", "di_m", "rho_kg_per_m3", "mu_pa_s"})
    g[key] = all[key];
  test::write_file(f.geometry, g.dump());
  return f;
}

const Files& files() {
  static const Files f = write_case(test::scratch_dir());
  return f;
}

TEST(CliDiagnose, NamesTheCauseWithTheStableFields) {
  const auto& f = files();
  const auto extended = (test::test_dir() / "extended.json").string();
  const auto r = run_hem("diagnose " + f.data + " --geometry " + f.geometry +
                         " --candidates drive_point_mass,force_sensor_lag,rubber_viscoelasticity"
                         " --no-pairs --json --extended-params " +
                         extended);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["cause"], "drive_point_mass");
  for (const char* key : {"cause", "ranking", "baseline", "extended", "gain", "summary"})
    EXPECT_TRUE(j.contains(key)) << key;
  ASSERT_EQ(j["ranking"].size(), 3u);
  for (const auto& m : j["ranking"]) {
    EXPECT_TRUE(m.contains("effect"));
    EXPECT_TRUE(m["heldout_rms"].is_number());
    EXPECT_TRUE(m["params"].is_object());
  }
  EXPECT_EQ(j["ranking"][0]["effect"], "drive_point_mass");
  EXPECT_GT(j["gain"].get<double>(), 10);
  EXPECT_NEAR(j["extended"]["params"]["effects"]["drive_point_mass"]["mr_kg"].get<double>(), 0.04,
              0.008);
  EXPECT_NEAR(j["extended"]["fitted"]["drive_point_mass.mr_kg"]["value"].get<double>(), 0.04,
              0.008);
  EXPECT_GT(j["extended"]["fitted"]["drive_point_mass.mr_kg"]["uncertainty"].get<double>(), 0);
  // SI kept, the unit named beside it, and the text a person reads in display units.
  const json& mass = j["extended"]["fitted"]["drive_point_mass.mr_kg"];
  EXPECT_EQ(mass["unit"], "kg");
  const std::string mass_text = mass["text"].get<std::string>();
  EXPECT_EQ(mass_text.rfind("mr = ", 0), 0u) << mass_text;
  EXPECT_TRUE(mass_text.ends_with(" g")) << mass_text;
  EXPECT_NEAR(std::stod(mass_text.substr(5)), 1e3 * mass["value"].get<double>(),
              mass["uncertainty"].get<double>() * 1e3);
  EXPECT_EQ(j["extended"]["fitted"]["kr_n_per_m"]["unit"], "N/m");
  EXPECT_TRUE(
      test::contains(j["extended"]["fitted"]["kr_n_per_m"]["text"].get<std::string>(), " N/mm"));
  EXPECT_EQ(j["extended"]["magnitude"]["unit"], "kg");
  EXPECT_EQ(j["extended"]["magnitude"]["text"], mass_text);
  // Each detection limit in SI with its unit; the text in display units, low to high.
  std::set<std::string> limits;
  for (const auto& d : j["detection_limits"]) {
    limits.insert(d["effect"].get<std::string>());
    EXPECT_TRUE(d["unit"].is_string()) << d.dump();
    if (d["effect"] == "force_sensor_lag") {
      EXPECT_EQ(d["unit"], "s");
      EXPECT_LT(d["limit"].get<double>(), 1e-4);  // seconds, not µs
      const std::string text = d["text"].get<std::string>();
      EXPECT_TRUE(test::contains(text, "µs would have been named"));
      EXPECT_TRUE(test::contains(text, "(realistic 20-300 µs)"));
    }
  }
  EXPECT_TRUE(limits.contains("force_sensor_lag"));
  EXPECT_GT(j["baseline"]["heldout_rms"].get<double>(),
            10 * j["extended"]["heldout_rms"].get<double>());
  EXPECT_FALSE(j["summary"].get<std::string>().empty());
  EXPECT_EQ(j["series"].size(), 12u);
  // The extended model is a hem-params file that `hem simulate` takes at once.
  const auto sim =
      run_hem("simulate --params " + extended + " --amplitude-mm 0.1 --freq-hz 100,200");
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  EXPECT_NE(sim.out.find("hem-frf v1"), std::string::npos);
}

// --rubber repeats: two rubber-only parts, 2 % apart either way of the mount's rubber, give
// the part-to-part scatter (2 %) the report uses and states. The parts are tested on the same
// rig, so its uncancelled 40 g are in their data too.
TEST(CliDiagnose, RepeatedRubberPartsGiveTheScatter) {
  const auto& f = files();
  std::string rubbers;
  for (const double scale : {0.98, 1.02}) {
    MountParams mount = preset("inertia-track-216").params;
    mount.effects.drive_point_mass = DrivePointMass{0.04};
    MountParams part = rubber_only(mount);
    part.kr_n_per_m *= scale;
    RigOptions options;
    options.noise_rel = 0.01;
    options.seed = scale < 1 ? 32 : 33;
    const auto path = (test::test_dir() / ("rubber" + std::to_string(options.seed) + ".csv"));
    std::ofstream out(path, std::ios::binary);
    FrfCsvOptions csv;
    csv.uncertainty_columns = true;
    write_frf_csv(out, estimate_frf(run_rig(part, protocol("case2"), options).dwells), csv);
    rubbers += " --rubber " + path.string();
  }
  const auto r = run_hem("diagnose " + f.data + " --geometry " + f.geometry + rubbers +
                         " --candidates drive_point_mass --no-pairs --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_NEAR(j["baseline"]["rubber_part"]["part_scatter"].get<double>(), 0.02, 0.003);
  EXPECT_EQ(j["cause"], "drive_point_mass");
  bool said = false;
  for (const auto& note : j["notes"])
    said = said || test::contains(note.get<std::string>(), "the 2 rubber parts'");
  EXPECT_TRUE(said) << j["notes"].dump();
}

TEST(CliDiagnose, BadInputIsAClearError) {
  const auto& f = files();
  auto r = run_hem("diagnose " + f.data);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("geometry"), std::string::npos) << r.err;
  r = run_hem("diagnose " + f.data + " --geometry " + f.geometry + " --candidates gremlins");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("gremlins"), std::string::npos) << r.err;
  r = run_hem("diagnose " + f.data + " --geometry " + f.geometry +
              " --candidates drive_point_mass,drive_point_mass");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("candidates names 'drive_point_mass' twice"), std::string::npos) << r.err;
  r = run_hem("diagnose /nonexistent.csv --geometry " + f.geometry);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("nonexistent"), std::string::npos) << r.err;
  const auto bad = (test::test_dir() / "bad.json").string();
  json negative = json::parse(test::read_file(f.geometry));
  negative["Ai_m2"] = -1;
  test::write_file(bad, negative.dump());
  r = run_hem("diagnose " + f.data + " --geometry " + bad);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("Ai_m2"), std::string::npos) << r.err;
  for (const char* scatter : {"-0.1", "3", "lots"}) {
    r = run_hem("diagnose " + f.data + " --geometry " + f.geometry + " --part-scatter " + scatter);
    EXPECT_EQ(r.exit_code, 2) << scatter;
    EXPECT_NE(r.err.find("scatter"), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
  }
}

}  // namespace
}  // namespace hem::server
