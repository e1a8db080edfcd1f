// A type 2 mount's decoupler identified from its data (issue 17, item 2): the sample's runs and
// an identified type 1 mount of the same track (REST `track_sample_ids`, CLI `--track`), the
// membrane fitted with the sample's own kr, br, Ap, Ku and Df (a different part: 2 % scatter), each
// parameter with its uncertainty and whether the data determine it; the two faces give the same
// numbers, and bad input is refused without touching what is stored.

#include <string>

#include "hem/model/decoupler.hpp"
#include "hem/model/presets.hpp"
#include "hem_server/params_json.hpp"
#include "rig_samples.hpp"

namespace hem::server {
namespace {

using nlohmann::json;
using test::json_of;
using test::TestServer;

// The release build only: two membrane fits, 100 s under the sanitizers, which run the next test
// (a held type 1 over REST: the REST face, the path UBSan found a bug in, and bad input, in one).
#if !HEM_TESTS_SANITIZED
TEST(DecouplerIdentify, TheMembraneOfATypeTwoSampleBothWays) {
  const auto dir = test::scratch_dir();
  TestServer server(test::options_at(dir / "hem.sqlite"));
  auto c = server.client();
  // The membrane's fit (with the nuisances tried) takes 10 s here.
  c.set_read_timeout(300, 0);
  const auto track_csv = test::write_rig_run(dir / "track.csv", "inertia-track-216", 1);
  const auto type2_csv = test::write_rig_run(dir / "type2.csv", "track-decoupler", 3);
  const long long track = test::upload_sample(c, "type 1", "inertia_track",
                                              test::demo_geometry("inertia-track-216"), track_csv);
  const long long type2 = test::upload_sample(c, "type 2", "track_decoupler",
                                              test::demo_geometry("inertia-track-216"), type2_csv);
  const std::string path = "/api/samples/" + std::to_string(type2) + "/identify";

  const json body{{"track_sample_ids", {track}}, {"global_fit", false}};
  const auto response = c.Post(path, body.dump(), "application/json");
  ASSERT_TRUE(response) << httplib::to_string(response.error());
  ASSERT_EQ(response->status, 201) << response->body;
  const json r = json_of(response);
  ASSERT_TRUE(r["decoupler"].is_object()) << r.dump(2);
  const json& d = r["decoupler"];
  EXPECT_EQ(d["type1_source"], "track_sample");
  // The values hem reports are the decoupler fit's (the sample's own rubber and chamber).
  EXPECT_EQ(r["source"], "decoupler_fit");
  EXPECT_EQ(r["route"], "decoupler");
  for (const char* key : {"kr_n_per_m", "Ap_m2", "Ku_n_per_m5", "Df"}) {
    SCOPED_TRACE(key);
    EXPECT_EQ(r[key], d["parameters"][key]["value"]);
    EXPECT_EQ(r["uncertainty"][key], d["parameters"][key]["uncertainty"]);
  }
  EXPECT_LT(d["reduced_chi2"].get<double>(), 20);
  EXPECT_GT(d["type1_reduced_chi2"].get<double>(), 1e4);
  // The preset's compliant membrane (the rig scatters kr, br, Ap, Ku and Df, not the membrane),
  // on the start's area, which is the preset's.
  const Decoupler truth = *preset("track-decoupler").params.effects.decoupler;
  const struct {
    const char* key;
    double value, tolerance_rel;
  } expected[] = {{"ld_m", truth.ld_m, 0.03},
                  {"gap_m", truth.gap_m, 0.03},
                  {"kd_n_per_m", truth.kd_n_per_m, 0.03},
                  {"cb_m_per_n", truth.cb_m_per_n, 0.03},
                  {"mm_kg", truth.mm_kg, 0.03},
                  {"cf_ns_per_m", truth.cf_ns_per_m, 0.06},
                  {"cm_ns_per_m", truth.cm_ns_per_m, 0.06}};
  for (const auto& e : expected) {
    SCOPED_TRACE(e.key);
    const json& p = d["parameters"][e.key];
    EXPECT_TRUE(test::near_rel(p["value"].get<double>(), e.value, e.tolerance_rel)) << p;
    EXPECT_TRUE(p["fitted"].get<bool>());
    EXPECT_TRUE(p["determined"].get<bool>()) << p;
    EXPECT_GT(p["uncertainty"].get<double>(), 0);
    EXPECT_LT(p["uncertainty"].get<double>(), 0.05 * p["value"].get<double>());
  }
  // Held, each saying why: the cage, and the compliant membrane's area and quadratic loss.
  for (const char* key : {"kc_n_per_m", "Ad_m2", "xi"}) {
    SCOPED_TRACE(key);
    EXPECT_FALSE(d["parameters"][key]["fitted"].get<bool>());
    EXPECT_TRUE(d["parameters"][key]["uncertainty"].is_null());
    EXPECT_TRUE(d["parameters"][key]["note"].is_string());
  }
  // The nuisances tried with the membrane: neither is kept on these data (no drift, no softening).
  ASSERT_EQ(d["nuisances"].size(), 2u);
  for (const auto& n : d["nuisances"]) {
    EXPECT_FALSE(n["kept"].get<bool>()) << n;
    EXPECT_TRUE(test::contains(n["note"].get<std::string>(), "not kept")) << n;
    EXPECT_GT(n["reduced_chi2"].get<double>(), 0);
  }
  EXPECT_TRUE(test::near_rel(d["membrane_resonance_hz"].get<double>(),
                             decoupler_resonance_hz(preset("track-decoupler").params), 0.03));

  // The stored model is the mount with its membrane.
  const auto models = c.Get("/api/samples/" + std::to_string(type2) + "/models");
  ASSERT_EQ(models->status, 200) << models->body;
  const json m = json_of(models)["models"].back();
  EXPECT_EQ(m["id"], r["model_id"]);
  EXPECT_EQ(m["label"], "identified (decoupler fit)");
  EXPECT_TRUE(test::near_rel(m["params"]["effects"]["decoupler"]["mm_kg"].get<double>(),
                             d["parameters"]["mm_kg"]["value"].get<double>(), 1e-12));

  // The command line on the same files: the same numbers.
  test::write_file(dir / "geometry.json", test::demo_geometry("inertia-track-216").dump());
  const auto g = (dir / "geometry.json").string();
  const auto cli =
      test::run_hem("identify " + type2_csv + " --geometry " + g + " --track " + track_csv +
                    " --track-geometry " + g + " --decoupler --no-fit --json");
  ASSERT_EQ(cli.exit_code, 0) << cli.err;
  const json j = json::parse(cli.out);
  for (const auto& [key, value] : d["parameters"].items()) {
    SCOPED_TRACE(key);
    EXPECT_TRUE(test::near_rel(j["decoupler"]["parameters"][key]["value"].get<double>(),
                               value["value"].get<double>(), 1e-9));
  }
  ASSERT_EQ(j["decoupler"]["nuisances"].size(), d["nuisances"].size());
  for (std::size_t i = 0; i < d["nuisances"].size(); ++i) {
    EXPECT_EQ(j["decoupler"]["nuisances"][i]["id"], d["nuisances"][i]["id"]);
    EXPECT_EQ(j["decoupler"]["nuisances"][i]["kept"], d["nuisances"][i]["kept"]);
    EXPECT_EQ(j["decoupler"]["nuisances"][i]["note"], d["nuisances"][i]["note"]);
  }

  // A type 1 sample gets no decoupler unless asked.
  const auto plain = c.Post("/api/samples/" + std::to_string(track) + "/identify",
                            R"({"global_fit": false})", "application/json");
  ASSERT_TRUE(plain) << httplib::to_string(plain.error());
  ASSERT_EQ(plain->status, 201) << plain->body;
  EXPECT_TRUE(json_of(plain)["decoupler"].is_null());

  // A sample the paper's method cannot take (a rigid membrane, no scatter: rig_samples.hpp) keeps
  // the given type 1 values, says why, and gets its membrane all the same, rigid.
  const auto exact_csv = test::write_rig_run(dir / "type2-exact.csv", test::rigid_type2(), 3, 0.0);
  test::write_file(dir / "type1.json", params_to_json(preset("inertia-track-216").params).dump());
  const auto held =
      test::run_hem("identify " + exact_csv + " --geometry " + g + " --type1 " +
                    (dir / "type1.json").string() + " --membrane rigid --no-fit --json");
  ASSERT_EQ(held.exit_code, 0) << held.err;
  const json h = json::parse(held.out);
  EXPECT_TRUE(test::contains(h["pim"]["untrusted_reason"], "held from type1_params"));
  EXPECT_EQ(h["decoupler"]["type1_source"], "type1_params");
  EXPECT_TRUE(test::near_rel(h["decoupler"]["parameters"]["Ad_m2"]["value"].get<double>(),
                             example_rigid_membrane().Ad_m2, 0.03));
  EXPECT_FALSE(h["decoupler"]["parameters"].contains("cb_m_per_n"));
}
#endif

// A type 2 sample the paper's method cannot take (a rigid membrane, no scatter: rig_samples.hpp),
// identified over REST on a stored type 1 model
// (`type1_model_id`): it keeps the type 1 values, says why, and gets its membrane all the same.
// Bad input is refused and leaves the identifications as they were.
TEST(DecouplerIdentify, OnAStoredTypeOneModelOverRest) {
  const auto dir = test::scratch_dir();
  TestServer server(test::options_at(dir / "hem.sqlite"));
  auto c = server.client();
  // One membrane fit: 40-50 s under the sanitizers.
  c.set_read_timeout(300, 0);
  const auto track_csv = test::write_rig_run(dir / "track.csv", "inertia-track-216", 1);
  const auto exact_csv = test::write_rig_run(dir / "type2-exact.csv", test::rigid_type2(), 3, 0.0);
  const auto geometry = test::demo_geometry("inertia-track-216");
  const long long track = test::upload_sample(c, "type 1", "inertia_track", geometry, track_csv);
  const long long type2 = test::upload_sample(c, "type 2", "track_decoupler", geometry, exact_csv);
  const auto type1 = c.Post("/api/samples/" + std::to_string(track) + "/identify",
                            R"({"global_fit": false})", "application/json");
  ASSERT_TRUE(type1) << httplib::to_string(type1.error());
  ASSERT_EQ(type1->status, 201) << type1->body;
  const long long model_id = json_of(type1)["model_id"].get<long long>();

  const std::string path = "/api/samples/" + std::to_string(type2) + "/identify";
  // The lab knows its membrane is rigid: the compliant starts are spared (under the sanitizers
  // they were two thirds of this test).
  const json body{
      {"type1_model_id", model_id}, {"global_fit", false}, {"decoupler_membrane", "rigid"}};
  const auto response = c.Post(path, body.dump(), "application/json");
  ASSERT_TRUE(response) << httplib::to_string(response.error());
  ASSERT_EQ(response->status, 201) << response->body;
  const json r = json_of(response);
  EXPECT_TRUE(test::contains(r["pim"]["untrusted_reason"], "held from type1_params")) << r["pim"];
  ASSERT_TRUE(r["decoupler"].is_object()) << r.dump(2);
  EXPECT_EQ(r["decoupler"]["type1_source"], "type1_params");
  EXPECT_TRUE(test::near_rel(r["decoupler"]["parameters"]["Ad_m2"]["value"].get<double>(),
                             example_rigid_membrane().Ad_m2, 0.03));
  EXPECT_EQ(r["decoupler"]["nuisances"].size(), 2u);
  EXPECT_FALSE(r["decoupler"]["parameters"].contains("cb_m_per_n"));

  // Bad input: an unknown type 1 model (404), a type 1 that already holds a decoupler (the CLI:
  // exit 2, the message names it); the sample's identifications stay as they were.
  const auto before = json_of(c.Get(path + "s"))["identifications"].size();
  EXPECT_EQ(c.Post(path, R"({"type1_model_id": 999})", "application/json")->status, 404);
  const auto soft = c.Post(path, R"({"decoupler_membrane": "soft"})", "application/json");
  ASSERT_TRUE(soft);
  EXPECT_EQ(soft->status, 400);
  EXPECT_TRUE(test::contains(soft->body,
                             "decoupler_membrane: the membrane's form must be any, "
                             "rigid or compliant, got 'soft'"))
      << soft->body;
  test::write_file(dir / "geometry.json", geometry.dump());
  test::write_file(dir / "with-decoupler.json",
                   params_to_json(preset("track-decoupler").params).dump());
  const auto refused =
      test::run_hem("identify " + exact_csv + " --geometry " + (dir / "geometry.json").string() +
                    " --type1 " + (dir / "with-decoupler.json").string() + " --no-fit");
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_TRUE(test::contains(refused.err, "already hold a decoupler")) << refused.err;
  const auto bad_form = test::run_hem("identify " + exact_csv + " --geometry " +
                                      (dir / "geometry.json").string() + " --membrane soft");
  EXPECT_EQ(bad_form.exit_code, 2);
  EXPECT_TRUE(test::contains(bad_form.err, "--membrane: the membrane's form must be"))
      << bad_form.err;
  EXPECT_EQ(json_of(c.Get(path + "s"))["identifications"].size(), before);
}

}  // namespace
}  // namespace hem::server
