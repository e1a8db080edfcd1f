// The orifice samples identified the paper's way (Section 2.4): Ku and Ap taken from identified
// inertia-track samples (REST `track_sample_ids`, CLI `--track`), the two faces giving
// the same numbers; without them the paper's PIM says why its Ap and Df cannot be trusted
// (fn inside the 50-200 Hz band it reads k_inf from) instead of printing numbers several times
// off. The data are the demo's: the paper's Table 3 protocol, 1 % noise, 2 % scatter.

#include <string>

#include "hem/model/presets.hpp"
#include "rig_samples.hpp"

namespace hem::server {
namespace {

using nlohmann::json;
using test::json_of;
using test::TestServer;

TEST(OrificeTrackParams, KuAndApFromTheTrackGiveThePapersDfBothWays) {
  const auto dir = test::scratch_dir();
  TestServer server(test::options_at(dir / "hem.sqlite"));
  auto c = server.client();
  // The paper's Ku of the orifices is the average over its three tracks (38.6 GN/m^5).
  json track_ids = json::array();
  std::string track_files, track_geometries;
  long long track = 0;
  for (const auto& [name, seed] :
       {std::pair{"inertia-track-216", 1}, std::pair{"inertia-track-121", 9},
        std::pair{"inertia-track-76", 11}}) {
    const auto csv = test::write_rig_run(dir / (std::string(name) + ".csv"), name, seed);
    track = test::upload_sample(c, name, "inertia_track", test::demo_geometry(name), csv);
    track_ids.push_back(track);
    const auto g = dir / (std::string(name) + ".json");
    test::write_file(g, test::demo_geometry(name).dump());
    if (!track_files.empty()) {
      track_files.push_back(',');
      track_geometries.push_back(',');
    }
    track_files.append(csv);
    track_geometries.append(g.string());
  }
  const struct {
    const char* preset;
    std::uint64_t seed;
    const char* kind;
    double Df_tolerance;
  } orifices[] = {// Measured: 9.46, 47.97, 96.85 (alone: 15.3, 10.4, 21.7, the issue's).
                  {"orifice-144", 13, "orifice", 0.12},
                  {"orifice-785", 15, "orifice", 0.04},
                  {"orifice-785-plate", 17, "orifice_plate", 0.04}};
  for (const auto& o : orifices) {
    SCOPED_TRACE(o.preset);
    const double Df = preset(o.preset).params.Df;
    const auto csv = test::write_rig_run(dir / (std::string(o.preset) + ".csv"), o.preset, o.seed);
    const long long id =
        test::upload_sample(c, o.preset, o.kind, test::demo_geometry(o.preset), csv);
    const std::string path = "/api/samples/" + std::to_string(id) + "/identify";

    // Without the track: the PIM gives no Ap or Df, and says why.
    const auto alone = c.Post(path, R"({"global_fit": false})", "application/json");
    ASSERT_EQ(alone->status, 201) << alone->body;
    const json a = json_of(alone);
    EXPECT_TRUE(a["pim"]["Df"].is_null());
    EXPECT_TRUE(a["pim"]["Ap_m2"].is_null());
    ASSERT_TRUE(a["pim"]["untrusted_reason"].is_string());
    EXPECT_TRUE(test::contains(a["pim"]["untrusted_reason"], "50-200 Hz band"));

    // With them: the orifice route, the paper's Df within 4 % (the small orifice 12 %: its k'
    // peak at 57 Hz falls between the 5 Hz steps of Case 2).
    const json body{{"track_sample_ids", track_ids}, {"global_fit", false}};
    const auto with = c.Post(path, body.dump(), "application/json");
    ASSERT_EQ(with->status, 201) << with->body;
    const json w = json_of(with);
    EXPECT_EQ(w["route"], "orifice");
    EXPECT_TRUE(w["pim"]["untrusted_reason"].is_null());
    std::cout << "[ " << o.preset << " ] PIM Df " << w["pim"]["Df"] << " (true " << Df
              << "), equivalent length " << w["pim"]["li_equivalent_m"] << " m\n";
    EXPECT_TRUE(test::near_rel(w["pim"]["Df"].get<double>(), Df, o.Df_tolerance));

    // The CLI on the same files: the same numbers. (Under the sanitizers for the first orifice
    // only: each run identifies the three tracks again.)
    if (HEM_TESTS_SANITIZED && &o != &orifices[0]) continue;
    test::write_file(dir / "orifice.json", test::demo_geometry(o.preset).dump());
    const auto cli = test::run_hem("identify " + csv + " --geometry " +
                                   (dir / "orifice.json").string() + " --track " + track_files +
                                   " --track-geometry " + track_geometries + " --no-fit --json");
    ASSERT_EQ(cli.exit_code, 0) << cli.err;
    const json j = json::parse(cli.out);
    for (const char* key : {"fn_hz", "Ku_n_per_m5", "Ap_m2", "Df", "li_equivalent_m"}) {
      SCOPED_TRACE(key);
      EXPECT_TRUE(test::near_rel(j[key].get<double>(), w[key].get<double>(), 1e-9));
      EXPECT_TRUE(test::near_rel(j["pim"][key].get<double>(), w["pim"][key].get<double>(), 1e-9));
    }
  }
  // An unknown track sample is the caller's mistake.
  const json bad{{"track_sample_id", 999}};
  EXPECT_EQ(
      c.Post("/api/samples/" + std::to_string(track) + "/identify", bad.dump(), "application/json")
          ->status,
      404);
}

}  // namespace
}  // namespace hem::server
