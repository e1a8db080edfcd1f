#pragma once
// Samples made on the virtual rig and stored over REST, for the server tests: the paper's
// Table 3 protocol with 1 % noise and 2 % scatter (the demo's data), written as
// hem-timeseries v1 and uploaded as a sample's run, with the geometry the demo stores.

#include <filesystem>
#include <fstream>
#include <string>

#include "hem/io/timeseries_csv.hpp"
#include "hem/measurement/rig.hpp"
#include "hem/model/decoupler.hpp"
#include "hem/model/presets.hpp"
#include "hem_server/params_json.hpp"
#include "http_test_server.hpp"

namespace hem::test {

// `scatter`: the sample-to-sample scatter of kr, br, Ap, Ku and Df (the demo's 2 %).
inline std::string write_rig_run(const std::filesystem::path& path, const MountParams& params,
                                 std::uint64_t seed, double scatter = 0.02) {
  RigOptions options;
  options.noise_rel = 0.01;
  options.scatter_rel = scatter;
  options.seed = seed;
  const auto run = run_rig(params, protocol("paper-table3"), options);
  std::ofstream out(path, std::ios::binary);
  write_timeseries_csv(out, run.dwells);
  return path.string();
}
inline std::string write_rig_run(const std::filesystem::path& path, const std::string& preset_name,
                                 std::uint64_t seed, double scatter = 0.02) {
  return write_rig_run(path, preset(preset_name).params, seed, scatter);
}

// A type 2 mount with the catalogue's rigid membrane on sample 1 (the track-decoupler preset
// before it was identified compliant): its membrane short-circuits the chamber so far at the
// high band's small amplitudes that k_inf falls to kr, and the paper's method cannot take it.
inline MountParams rigid_type2() {
  MountParams p = preset("inertia-track-216").params;
  p.effects.decoupler = example_rigid_membrane();
  return p;
}

// What the demo stores of a sample: geometry and fluid (li: the track's, or the orifice's
// equivalent length of the preset).
inline nlohmann::json demo_geometry(const std::string& preset_name) {
  const nlohmann::json all = server::params_to_json(preset(preset_name).params);
  nlohmann::json g;
  for (const char* key : {"Ai_m2", "li_m", "di_m", "rho_kg_per_m3", "mu_pa_s"})
    g[key] = all[key];
  return g;
}

// A new sample with the run in `csv_path`; its id.
inline long long upload_sample(httplib::Client& c, const std::string& name, const std::string& kind,
                               const nlohmann::json& geometry, const std::string& csv_path) {
  const nlohmann::json body{{"name", name}, {"kind", kind}, {"geometry", geometry}};
  const auto created = c.Post("/api/samples", body.dump(), "application/json");
  EXPECT_EQ(created->status, 201) << created->body;
  const long long id = json_of(created)["id"].get<long long>();
  std::ifstream in(csv_path, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  const auto run =
      c.Post("/api/samples/" + std::to_string(id) + "/runs?file_name=run.csv", text, "text/csv");
  EXPECT_EQ(run->status, 201) << run->body;
  return id;
}

}  // namespace hem::test
