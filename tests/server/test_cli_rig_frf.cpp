// `hem rig` and `hem frf` as a user runs them: the real binary, real files.

#include <sstream>

#include "cli_test.hpp"
#include "hem/model/presets.hpp"
#include "hem/model/time_domain.hpp"
#include "hem/support/units.hpp"
#include "hem_server/params_json.hpp"
#include "hem_test.hpp"

namespace hem::server {
namespace {

using test::expect_usage_error;
using test::run_hem;

TEST(CliRigFrf, RigThenFrfGivesTheModelsStiffness) {
  const auto dir = test::scratch_dir();
  const auto rig = run_hem(
      "rig --preset sample1 --protocol custom --amplitude-mm 0.4,1 "
      "--freq-hz 10,16,40 --noise 0");
  ASSERT_EQ(rig.exit_code, 0) << rig.err;
  EXPECT_EQ(rig.out.rfind("# hem-timeseries v1\n", 0), 0u);
  EXPECT_NE(rig.out.find("# truth: {"), std::string::npos);
  test::write_file(dir / "run.csv", rig.out);
  const auto frf = run_hem("frf " + (dir / "run.csv").string());
  ASSERT_EQ(frf.exit_code, 0) << frf.err;
  const auto rows = test::parse_csv_text(frf.out);
  ASSERT_EQ(rows.size(), 6u);
  for (const auto& row : rows) {
    const double f = row.at("frequency_hz");
    const double a = units::mm_to_m(row.at("amplitude_mm"));
    const auto k = simulate_dwell(preset("sample1").params, f, a).stiffness_n_per_m * 1e-3;
    const double scale = std::abs(k);
    EXPECT_NEAR(row.at("k_n_per_mm"), k.real(), 1e-6 * scale) << f;
    EXPECT_NEAR(row.at("k2_n_per_mm"), k.imag(), 1e-6 * scale) << f;
    EXPECT_EQ(row.at("n_periods"), 32);
    // Noise-free: what is left after 10 harmonics is their tail and rounding.
    EXPECT_LT(row.at("k_uncertainty_n_per_mm"), 1e-5 * scale);
  }
}

TEST(CliRigFrf, SeedsReproduceAndNoiseShowsInTheUncertainty) {
  const auto dir = test::scratch_dir();
  const std::string args =
      "rig --preset orifice-144 --protocol custom --amplitude-mm 0.1 "
      "--freq-hz 40:80:20 --noise 0.01 --seed 11";
  const auto first = run_hem(args);
  const auto second = run_hem(args);
  const auto other = run_hem(args + "1");
  ASSERT_EQ(first.exit_code, 0) << first.err;
  EXPECT_EQ(first.out, second.out);
  EXPECT_NE(first.out, other.out);
  test::write_file(dir / "run.csv", first.out);
  const auto rows = test::parse_csv_text(run_hem("frf " + (dir / "run.csv").string()).out);
  ASSERT_EQ(rows.size(), 3u);
  for (const auto& row : rows) {
    // 1 % noise on 1024 samples: about 1 % / sqrt(512) of |K*| on k and on k'.
    const double modulus = row.at("modulus_n_per_mm");
    EXPECT_GT(row.at("k_uncertainty_n_per_mm"), 0.2e-2 / std::sqrt(512.0) * modulus);
    EXPECT_LT(row.at("k_uncertainty_n_per_mm"), 5e-2 / std::sqrt(512.0) * modulus);
  }
}

TEST(CliRigFrf, RigWithEffectsFromTheParamsFile) {
  const auto dir = test::scratch_dir();
  auto j = params_to_json(preset("sample1").params);
  j["effects"] = {{"drive_point_mass", {{"mr_kg", 0.05}}}};
  test::write_file(dir / "P.json", j.dump());
  const auto rig = run_hem("rig --params " + (dir / "P.json").string() +
                           " --protocol custom --amplitude-mm 0.05 --freq-hz 150 --noise 0");
  ASSERT_EQ(rig.exit_code, 0) << rig.err;
  test::write_file(dir / "run.csv", rig.out);
  const auto rows = test::parse_csv_text(run_hem("frf " + (dir / "run.csv").string()).out);
  ASSERT_EQ(rows.size(), 1u);
  const auto plain = simulate_dwell(preset("sample1").params, 150, units::mm_to_m(0.05));
  const double w = units::hz_to_rad_per_s(150);
  EXPECT_NEAR(rows[0].at("k_n_per_mm") - plain.stiffness_n_per_m.real() * 1e-3,
              -0.05 * w * w * 1e-3, 1e-3 * 0.05 * w * w * 1e-3);
}

TEST(CliRigFrf, RigBadArguments) {
  test::scratch_dir();
  expect_usage_error("rig --preset sample1 --protocol case9", "unknown protocol 'case9'");
  expect_usage_error("rig --preset sample1 --noise -0.1", "rig noise must be a fraction");
  expect_usage_error("rig --preset sample1 --seed 1.5", "--seed must be a whole number");
  expect_usage_error("rig --preset sample1 --protocol case1 --freq-hz 10",
                     "go with --protocol custom");
  expect_usage_error("rig --preset sample1 --protocol custom --freq-hz 10",
                     "missing required option --amplitude-mm");
  expect_usage_error("rig --amplitude-mm 1 --freq-hz 10",
                     "missing --params P.json or --preset NAME");
  auto j = params_to_json(preset("sample1").params);
  j["effects"] = {{"bubbles", {{"V0_m3", 1e-5}}}};
  const auto dir = test::test_dir();
  test::write_file(dir / "P.json", j.dump());
  expect_usage_error("rig --params " + (dir / "P.json").string(), "unknown effect 'bubbles'");
  j["effects"] = {{"entrained_air", {{"V0", 1e-5}}}};
  test::write_file(dir / "P.json", j.dump());
  expect_usage_error("rig --params " + (dir / "P.json").string(),
                     "effect entrained_air: missing V0_m3");
  j["effects"] = {{"force_sensor_lag", {{"tau_s", -1}}}};
  test::write_file(dir / "P.json", j.dump());
  expect_usage_error("rig --params " + (dir / "P.json").string(), "tau_s must be within ±0.01 s");
}

// Each bad-input case of interfaces.md through `hem frf`: exit 2, the line and column named.
struct BadFile {
  const char* name;
  std::string text;
  std::string message;
};

std::string header() {
  return "# hem-timeseries v1\namplitude_mm,frequency_hz,time_s,displacement_mm,force_n\n";
}

// Two periods of a 10 Hz dwell at 4 points a period, with `row` (0-based) replaced.
std::string dwell_with(int row, const std::string& replacement) {
  std::string text = header();
  for (int k = 0; k < 8; ++k) {
    if (k == row) {
      text += replacement + "\n";
      continue;
    }
    const double t = k * 0.025;
    text += "0.4,10," + std::to_string(t) + "," +
            std::to_string(0.4 * std::sin(20 * units::kPi * t)) + "," +
            std::to_string(100 * std::sin(20 * units::kPi * t)) + "\n";
  }
  return text;
}

TEST(CliRigFrf, FrfNamesLineAndColumnOfBadInput) {
  const auto dir = test::scratch_dir();
  const BadFile cases[] = {
      {"missing_column",
       "# hem-timeseries v1\namplitude_mm,frequency_hz,time_s,force_n\n0.4,10,0,1\n",
       "missing column 'displacement_mm'"},
      {"text", dwell_with(3, "0.4,10,0.075,abc,1"),
       "line 6, column 4 (displacement_mm): 'abc' is not a number"},
      {"nan", dwell_with(2, "0.4,10,0.05,0.1,nan"), "line 5, column 5 (force_n)"},
      {"negative_frequency", dwell_with(0, "0.4,-10,0,0,0"), "line 3, column 2 (frequency_hz)"},
      {"zero_amplitude", dwell_with(0, "0,10,0,0,0"), "line 3, column 1 (amplitude_mm)"},
      {"truncated", dwell_with(4, "0.4,10,0.1"), "line 7"},
      {"not_monotonic", dwell_with(5, "0.4,10,0.01,0,0"), "line 8, column 3 (time_s)"},
      {"duplicate_header",
       "# hem-timeseries v1\namplitude_mm,frequency_hz,time_s,time_s,displacement_mm,force_n\n",
       "line 2"},
      {"one_period", header() + "0.4,10,0,0,0\n0.4,10,0.05,0,0\n",
       "spans 1 periods; at least 2 are needed"},
  };
  for (const auto& c : cases) {
    const auto path = dir / (std::string(c.name) + ".csv");
    test::write_file(path, c.text);
    const auto r = run_hem("frf " + path.string());
    EXPECT_EQ(r.exit_code, 2) << c.name << ": " << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.name << ": " << r.err;
    EXPECT_NE(r.err.find(path.string()), std::string::npos) << c.name << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << c.name;
  }
  // A good file passes; over a small size limit it is refused.
  const auto good = dir / "good.csv";
  test::write_file(good, dwell_with(-1, ""));
  EXPECT_EQ(run_hem("frf " + good.string()).exit_code, 0) << run_hem("frf " + good.string()).err;
  expect_usage_error("frf " + good.string() + " --max-bytes 100",
                     "larger than the limit of 100 bytes");
  expect_usage_error("frf /nonexistent.csv", "cannot open /nonexistent.csv");
  expect_usage_error("frf", "give one DATA.csv");
}

}  // namespace
}  // namespace hem::server
