// `hem fixed-points`: both CSV formats in, the JSON fields and units of docs/formats.md out, the
// model's fixed points beside the data's, and exit 2 with a message for bad input.

#include <cmath>
#include <nlohmann/json.hpp>

#include "hem/model/equivalent_linear.hpp"
#include "hem/model/presets.hpp"
#include "hem/support/units.hpp"
#include "hem_test.hpp"

namespace hem {
namespace {

using test::contains;
using test::run_hem;

// Noise-free model curves of sample 1 at two amplitudes, hem-frf v1.
std::string simulated_frf(const std::string& amplitudes_mm = "0.4,1.0") {
  const auto r =
      run_hem("simulate --preset sample1 --amplitude-mm " + amplitudes_mm + " --freq-hz 2:50:0.5");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return r.out;
}

TEST(CliFixedPoints, FrfFileGivesTheFixedPointsInDisplayUnits) {
  const auto dir = test::scratch_dir();
  test::write_file(dir / "frf.csv", simulated_frf());
  const auto r = run_hem("fixed-points \"" + (dir / "frf.csv").string() + "\" --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto json = nlohmann::json::parse(r.out);
  for (const char* key : {"P", "Q", "R", "S", "T"}) {
    ASSERT_TRUE(json.contains(key)) << key;
    ASSERT_TRUE(json[key].is_array()) << key;
    for (const auto& entry : json[key]) {
      for (const char* field : {"frequency_hz", "value", "spread_hz", "crossings",
                                "frequency_uncertainty_hz", "value_uncertainty", "members"}) {
        EXPECT_TRUE(entry.contains(field)) << key << "." << field;
      }
    }
  }
  const auto& params = preset("sample1").params;
  const auto& q = json["Q"].at(0);
  EXPECT_NEAR(q["frequency_hz"].get<double>(), natural_frequency_hz(params), 1e-3);
  // N/mm: kr + Ap^2 Ku = 552.6 N/mm.
  EXPECT_NEAR(q["value"].get<double>(), units::n_per_m_to_n_per_mm(q_point(params).value), 0.1);
  EXPECT_EQ(q["crossings"].get<int>(), 1);
  // R in degrees, T in N s/mm: plausible magnitudes, not radians or N s/m.
  for (const auto& r_point : json["R"]) {
    EXPECT_GT(r_point["value"].get<double>(), 5);
    EXPECT_LT(r_point["value"].get<double>(), 90);
  }
  for (const auto& t_point : json["T"]) {
    EXPECT_GT(t_point["value"].get<double>(), 0.1);
    EXPECT_LT(t_point["value"].get<double>(), 100);
  }
  EXPECT_EQ(json["amplitudes_mm"], nlohmann::json::parse("[0.4, 1.0]"));
  EXPECT_TRUE(json["message"].is_string());
  EXPECT_FALSE(json.contains("predicted"));
}

TEST(CliFixedPoints, PresetAddsTheModelsFixedPoints) {
  const auto dir = test::scratch_dir();
  test::write_file(dir / "frf.csv", simulated_frf("0.4,0.6,1.0"));
  const auto r =
      run_hem("fixed-points \"" + (dir / "frf.csv").string() + "\" --json --preset sample1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto json = nlohmann::json::parse(r.out);
  ASSERT_TRUE(json.contains("predicted"));
  const auto& predicted = json["predicted"];
  ASSERT_EQ(predicted["Q"].size(), 1u);
  EXPECT_TRUE(predicted["Q"][0]["closed_form"].get<bool>());
  EXPECT_EQ(predicted["Q"][0]["crossings"].get<int>(), 3);
  EXPECT_NEAR(predicted["Q"][0]["frequency_hz"].get<double>(),
              json["Q"].at(0)["frequency_hz"].get<double>(), 1e-3);
  EXPECT_EQ(predicted["S"].size(), 2u);
  EXPECT_TRUE(contains(predicted["message"].get<std::string>(), "P found numerically"));
  // A readable table without --json.
  const auto table =
      run_hem("fixed-points \"" + (dir / "frf.csv").string() + "\" --preset sample1");
  ASSERT_EQ(table.exit_code, 0) << table.err;
  EXPECT_TRUE(contains(table.out, "spread_hz"));
  EXPECT_TRUE(contains(table.out, "closed form"));
  EXPECT_TRUE(contains(table.out, "the model's (sample1)"));
}

TEST(CliFixedPoints, TimeSeriesAreReducedFirst) {
  const auto dir = test::scratch_dir();
  const auto rig = run_hem(
      "rig --preset sample1 --protocol custom --amplitude-mm 0.4,1.0 --freq-hz 10:24:2 "
      "--noise 0.01 --seed 5");
  ASSERT_EQ(rig.exit_code, 0) << rig.err;
  test::write_file(dir / "ts.csv", rig.out);
  const auto r = run_hem("fixed-points \"" + (dir / "ts.csv").string() + "\" --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(contains(r.err, "16 dwells reduced"));
  const auto json = nlohmann::json::parse(r.out);
  ASSERT_EQ(json["Q"].size(), 1u) << json["message"];
  EXPECT_NEAR(json["Q"][0]["frequency_hz"].get<double>(),
              natural_frequency_hz(preset("sample1").params), 0.1);
  EXPECT_GT(json["Q"][0]["frequency_uncertainty_hz"].get<double>(), 0);
  // From stdin too.
  const auto piped = run_hem("fixed-points - --json", rig.out);
  ASSERT_EQ(piped.exit_code, 0) << piped.err;
  EXPECT_EQ(nlohmann::json::parse(piped.out)["Q"], json["Q"]);
}

TEST(CliFixedPoints, OneAmplitudeIsNotAnError) {
  const auto dir = test::scratch_dir();
  test::write_file(dir / "one.csv", simulated_frf("0.4"));
  const auto r = run_hem("fixed-points \"" + (dir / "one.csv").string() + "\" --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto json = nlohmann::json::parse(r.out);
  for (const char* key : {"P", "Q", "R", "S", "T"})
    EXPECT_TRUE(json[key].empty()) << key;
  EXPECT_TRUE(contains(json["message"].get<std::string>(), "one amplitude only"));
}

TEST(CliFixedPoints, BadInputExitsTwoWithAMessage) {
  const auto dir = test::scratch_dir();
  EXPECT_EQ(run_hem("fixed-points --help").exit_code, 0);
  const auto none = run_hem("fixed-points --json");
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_TRUE(contains(none.err, "give one DATA.csv"));
  const auto missing = run_hem("fixed-points \"" + (dir / "nope.csv").string() + "\"");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_TRUE(contains(missing.err, "cannot open"));
  test::write_file(dir / "other.csv", "a,b\n1,2\n");
  const auto other = run_hem("fixed-points \"" + (dir / "other.csv").string() + "\"");
  EXPECT_EQ(other.exit_code, 2);
  EXPECT_TRUE(contains(other.err, "neither hem-frf v1 nor hem-timeseries v1"));
  test::write_file(dir / "bad.csv",
                   "# hem-frf v1\namplitude_mm,frequency_hz,k_n_per_mm,k2_n_per_mm\n"
                   "0.4,10,300,50\n0.4,12,abc,60\n");
  const auto bad = run_hem("fixed-points \"" + (dir / "bad.csv").string() + "\"");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_TRUE(contains(bad.err, "line 4"));
  EXPECT_TRUE(contains(bad.err, "bad.csv"));
  test::write_file(dir / "frf.csv", simulated_frf());
  const auto both = run_hem("fixed-points \"" + (dir / "frf.csv").string() +
                            "\" --preset sample1 --params x.json");
  EXPECT_EQ(both.exit_code, 2);
  EXPECT_EQ(run_hem("fixed-points \"" + (dir / "frf.csv").string() + "\" --preset nope").exit_code,
            2);
  EXPECT_EQ(run_hem("fixed-points \"" + (dir / "frf.csv").string() + "\" --bogus").exit_code, 2);
}

}  // namespace
}  // namespace hem
