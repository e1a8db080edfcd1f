// `hem identify` as a user runs it: rig data in both CSV formats, a geometry file, the rubber.

#include <fstream>
#include <string>

#include "hem/io/frf_csv.hpp"
#include "hem/io/timeseries_csv.hpp"
#include "hem/measurement/rig.hpp"
#include "hem/measurement/signal.hpp"
#include "hem/model/equivalent_linear.hpp"
#include "hem/model/presets.hpp"
#include "hem/support/units.hpp"
#include "hem_server/params_json.hpp"
#include "hem_test.hpp"

namespace hem::server {
namespace {

using nlohmann::json;
using test::run_hem;

RigRun rig(const std::string& preset_name, const std::string& protocol_name, std::uint64_t seed,
           std::span<const DwellPlan> plan = {}) {
  RigOptions options;
  options.noise_rel = 0.01;
  options.seed = seed;
  const auto dwells =
      plan.empty() ? protocol(protocol_name) : std::vector(plan.begin(), plan.end());
  return run_rig(preset(preset_name).params, dwells, options);
}

std::string write_timeseries(const std::filesystem::path& path, const RigRun& run) {
  std::ofstream out(path, std::ios::binary);
  write_timeseries_csv(out, run.dwells);
  return path.string();
}

std::string write_frf(const std::filesystem::path& path, const RigRun& run) {
  std::ofstream out(path, std::ios::binary);
  FrfCsvOptions options;
  options.uncertainty_columns = true;
  write_frf_csv(out, estimate_frf(run.dwells), options);
  return path.string();
}

// Geometry and fluid of a preset, plus `extra` keys.
std::string write_geometry(const std::filesystem::path& path, const std::string& preset_name,
                           const json& extra, bool with_length = true) {
  const json all = params_to_json(preset(preset_name).params);
  json g{{"format", "hem-params v1"}};
  for (const char* key : {"Ai_m2", "di_m", "rho_kg_per_m3", "mu_pa_s"})
    g[key] = all[key];
  if (with_length) g["li_m"] = all["li_m"];
  for (const auto& [key, value] : extra.items())
    g[key] = value;
  test::write_file(path, g.dump());
  return path.string();
}

const char* const kStableKeys[] = {"fn_hz",       "Ku_n_per_m5",   "Ap_m2", "kr_n_per_m",
                                   "br_ns_per_m", "k_inf_n_per_m", "Df",    "li_equivalent_m"};

TEST(CliIdentify, TrackFromTimeSignalsWithRubber) {
  const auto dir = test::scratch_dir();
  const auto data =
      write_timeseries(dir / "track.csv", rig("inertia-track-216", "paper-table3", 3));
  const auto rubber = write_frf(dir / "rubber.csv", rig("rubber", "case1", 4));
  const auto geometry = write_geometry(dir / "g.json", "inertia-track-216", json::object());
  const auto r =
      run_hem("identify " + data + " --geometry " + geometry + " --rubber " + rubber + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  for (const char* key : kStableKeys) {
    ASSERT_TRUE(j.contains(key) && j[key].is_number()) << key;
    ASSERT_TRUE(j["uncertainty"].contains(key) && j["uncertainty"][key].is_number()) << key;
  }
  const MountParams& truth = preset("inertia-track-216").params;
  EXPECT_EQ(j["route"], "inertia_track");
  EXPECT_EQ(j["kr_source"], "rubber");
  EXPECT_NEAR(j["fn_hz"].get<double>(), natural_frequency_hz(truth), 0.1);
  EXPECT_TRUE(test::near_rel(j["Ku_n_per_m5"].get<double>(), truth.Ku_n_per_m5, 0.02));
  EXPECT_TRUE(test::near_rel(j["Ap_m2"].get<double>(), truth.Ap_m2, 0.01));
  EXPECT_TRUE(test::near_rel(j["Df"].get<double>(), truth.Df, 0.05));
  EXPECT_TRUE(test::near_rel(j["kr_n_per_m"].get<double>(), truth.kr_n_per_m, 0.01));
  EXPECT_GT(j["uncertainty"]["Ap_m2"].get<double>(), 0);
  for (const char* section : {"pim", "pim_corrected", "global_fit"})
    EXPECT_TRUE(j[section].is_object()) << section;
  EXPECT_TRUE(j["Ap_m2_from_PQ"].is_number());
  EXPECT_GT(j["k_inf_bias_n_per_m"].get<double>(), 0);
  EXPECT_GT(j["pim"]["Ap_m2"].get<double>(), j["Ap_m2"].get<double>());  // the paper's bias
  const auto& fit = j["global_fit"];
  EXPECT_EQ(fit["termination"], "CONVERGENCE");
  EXPECT_TRUE(fit["reduced_chi2"].is_number());
  EXPECT_EQ(fit["correlation"]["matrix"].size(), fit["correlation"]["keys"].size());
  EXPECT_EQ(fit["residuals"].size(), 4u);
}

TEST(CliIdentify, OrificeWithKnownKuAndApGivesItsEquivalentLength) {
  const auto dir = test::scratch_dir();
  const auto data = write_frf(dir / "orifice.csv", rig("orifice-144", "case2", 5));
  const MountParams& truth = preset("orifice-144").params;
  // li_m is the physical length here (Table 2: 13.20 mm); kr, br known too.
  const auto geometry = write_geometry(dir / "g.json", "orifice-144",
                                       {{"Ku_n_per_m5", truth.Ku_n_per_m5},
                                        {"Ap_m2", truth.Ap_m2},
                                        {"li_m", 13.20e-3},
                                        {"kr_n_per_m", truth.kr_n_per_m},
                                        {"br_ns_per_m", truth.br_ns_per_m}},
                                       false);
  const auto r = run_hem("identify " + data + " --geometry " + geometry + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["route"], "orifice");
  EXPECT_EQ(j["kr_source"], "known");
  EXPECT_DOUBLE_EQ(j["Ku_n_per_m5"].get<double>(), truth.Ku_n_per_m5);
  EXPECT_TRUE(test::near_rel(j["li_equivalent_m"].get<double>(), truth.li_m, 0.01));
  EXPECT_TRUE(test::near_rel(j["Df"].get<double>(), truth.Df, 0.05));
  EXPECT_NEAR(j["fn_hz"].get<double>(), natural_frequency_hz(truth), 0.1);
}

TEST(CliIdentify, WithoutRubberKrAndBrAreFitted) {
  const auto dir = test::scratch_dir();
  const auto data = write_frf(dir / "track.csv", rig("inertia-track-216", "paper-table3", 6));
  const auto geometry = write_geometry(dir / "g.json", "inertia-track-216", json::object());
  const auto r = run_hem("identify " + data + " --geometry " + geometry + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["kr_source"], "global_fit");
  EXPECT_EQ(j["br_source"], "global_fit");
  const MountParams& truth = preset("inertia-track-216").params;
  EXPECT_TRUE(test::near_rel(j["kr_n_per_m"].get<double>(), truth.kr_n_per_m, 0.01));
  EXPECT_TRUE(test::near_rel(j["Ap_m2"].get<double>(), truth.Ap_m2, 0.01));
  EXPECT_GT(j["uncertainty"]["kr_n_per_m"].get<double>(), 0);
  const auto text = run_hem("identify " + data + " --geometry " + geometry);
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_TRUE(test::contains(text.out, "fn = "));
}

TEST(CliIdentify, BadInput) {
  const auto dir = test::scratch_dir();
  const auto track = rig("inertia-track-216", "case1", 7);
  const auto data = write_frf(dir / "track.csv", track);
  // Missing geometry key: exit 2 naming it.
  const auto no_di = write_geometry(dir / "no_di.json", "inertia-track-216", json::object());
  {
    json g = json::parse(test::read_file(no_di));
    g.erase("di_m");
    test::write_file(no_di, g.dump());
  }
  auto r = run_hem("identify " + data + " --geometry " + no_di + " --json");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(test::contains(r.err, "di_m"));
  const auto geometry = write_geometry(dir / "g.json", "inertia-track-216", json::object());
  r = run_hem("identify " + data + " --json");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(test::contains(r.err, "geometry"));
  // One amplitude: no Q, no number.
  const DwellPlan one[] = {{1e-3, 10}, {1e-3, 16}, {1e-3, 20}, {1e-3, 30}};
  const auto single = write_frf(dir / "one.csv", rig("inertia-track-216", "", 8, one));
  r = run_hem("identify " + single + " --geometry " + geometry + " --json");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(test::contains(r.err, "no fixed point Q"));
  EXPECT_TRUE(r.out.empty());
  // A "rubber" file that is an HEM.
  r = run_hem("identify " + data + " --geometry " + geometry + " --rubber " + data + " --json");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(test::contains(r.err, "fluid resonance"));
  EXPECT_TRUE(r.out.empty());
  // A track named twice (REST refuses a repeated track_sample_ids entry alike).
  r = run_hem("identify " + data + " --geometry " + geometry + " --track " + data + "," + data +
              " --track-geometry " + geometry + "," + geometry + " --json");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(test::contains(r.err, "twice; give each file once")) << r.err;
  EXPECT_TRUE(r.out.empty());
}

}  // namespace
}  // namespace hem::server
