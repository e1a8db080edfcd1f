#pragma once
// Samples made on the virtual rig and stored over REST, for the server tests: the paper's
// Table 3 protocol with 1 % noise and 2 % scatter (the demo's data), written as
// hem-timeseries v1 and uploaded as a sample's run.

#include <filesystem>
#include <fstream>
#include <string>

#include "hem/io/timeseries_csv.hpp"
#include "hem/measurement/rig.hpp"
#include "hem/model/presets.hpp"
#include "http_test_server.hpp"

namespace hem::test {

inline std::string write_rig_run(const std::filesystem::path& path, const std::string& preset_name,
                                 std::uint64_t seed) {
  RigOptions options;
  options.noise_rel = 0.01;
  options.scatter_rel = 0.02;
  options.seed = seed;
  const auto run = run_rig(preset(preset_name).params, protocol("paper-table3"), options);
  std::ofstream out(path, std::ios::binary);
  write_timeseries_csv(out, run.dwells);
  return path.string();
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
