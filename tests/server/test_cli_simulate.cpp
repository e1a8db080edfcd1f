// `hem simulate` run as a user runs it: the real binary, real files, exit codes and messages.

#include <sstream>

#include "cli_test.hpp"
#include "hem/model/equivalent_linear.hpp"
#include "hem/model/presets.hpp"
#include "hem/support/units.hpp"
#include "hem_server/params_json.hpp"
#include "hem_test.hpp"

namespace hem::server {
namespace {

using test::expect_usage_error;
using test::params_file;
using test::run_hem;
using test::sample1_json;

TEST(CliSimulate, EquivalentLinearFromParamsFile) {
  test::scratch_dir();
  const auto r = run_hem("simulate --params " + params_file(sample1_json()) +
                         " --amplitude-mm 0.4,1.0 --freq-hz 2:50:2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.rfind("# hem-frf v1\n", 0), 0u);
  const auto rows = test::parse_csv_text(r.out);
  ASSERT_EQ(rows.size(), 50u);
  const EquivalentLinearModel model(preset("sample1").params);
  for (const auto& row : rows) {
    const auto k = model.stiffness(row.at("frequency_hz"), row.at("amplitude_mm") * 1e-3) * 1e-3;
    EXPECT_DOUBLE_EQ(row.at("k_n_per_mm"), k.real());  // printed digits read back exactly
    EXPECT_DOUBLE_EQ(row.at("k2_n_per_mm"), k.imag());
    EXPECT_DOUBLE_EQ(row.at("modulus_n_per_mm"), std::abs(k));
  }
}

TEST(CliSimulate, PresetAndTimeDomain) {
  test::scratch_dir();
  const auto r =
      run_hem("simulate --preset sample1 --amplitude-mm 1 --freq-hz 16 --method time-domain");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto rows = test::parse_csv_text(r.out);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_NEAR(rows[0].at("k_n_per_mm"), 518.5887642, 5e-4);  // the independent reference
  EXPECT_NEAR(rows[0].at("describing_function_error_rel"), 0.0149, 0.0015);
  EXPECT_EQ(rows[0].at("n_periods"), 32);
  EXPECT_GT(rows[0].at("thd"), 0.001);
  EXPECT_NE(r.err.find("largest describing-function error"), std::string::npos) << r.err;
}

// A decoupler mount (the paper's types 2 and 3) simulates by the default method too: the
// equivalent-linear model holds its membrane (by the harmonic balance), within a few per cent
// of the time domain at the Case 2 amplitude (measured: 1.3 % at most at 100-200 Hz).
TEST(CliSimulate, ADecouplerMountWithoutTheTimeDomain) {
  test::scratch_dir();
  const std::string grid = " --amplitude-mm 0.05 --freq-hz 100:200:50";
  const auto linear = run_hem("simulate --preset track-decoupler" + grid);
  ASSERT_EQ(linear.exit_code, 0) << linear.err;
  const auto td = run_hem("simulate --preset track-decoupler --method time-domain" + grid);
  ASSERT_EQ(td.exit_code, 0) << td.err;
  const auto a = test::parse_csv_text(linear.out), b = test::parse_csv_text(td.out);
  ASSERT_EQ(a.size(), 3u);
  ASSERT_EQ(b.size(), 3u);
  for (std::size_t i = 0; i < a.size(); ++i) {
    SCOPED_TRACE(a[i].at("frequency_hz"));
    EXPECT_TRUE(test::near_rel(a[i].at("modulus_n_per_mm"), b[i].at("modulus_n_per_mm"), 0.03));
  }
}

TEST(CliSimulate, HelpVersionAndPresets) {
  test::scratch_dir();
  auto r = run_hem("simulate --help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("--amplitude-mm"), std::string::npos);
  r = run_hem("--version");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.out, "hem " HEM_VERSION "\n");
  r = run_hem("--help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("simulate"), std::string::npos);
  r = run_hem("presets");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("orifice-785-plate"), std::string::npos);
  r = run_hem("presets orifice-144");
  ASSERT_EQ(r.exit_code, 0);
  EXPECT_EQ(nlohmann::json::parse(r.out)["Df"].get<double>(), 10.62);
  r = run_hem("");
  EXPECT_EQ(r.exit_code, 2);
}

TEST(CliSimulate, MissingKeyIsNamed) {
  test::scratch_dir();
  auto j = sample1_json();
  j.erase("Ku_n_per_m5");
  expect_usage_error("simulate --params " + params_file(j) + " --amplitude-mm 1 --freq-hz 10",
                     "missing parameter Ku_n_per_m5");
}

TEST(CliSimulate, NegativeAreaIsNamed) {
  test::scratch_dir();
  auto j = sample1_json();
  j["Ap_m2"] = -2.9e-3;
  expect_usage_error("simulate --params " + params_file(j) + " --amplitude-mm 1 --freq-hz 10",
                     "Ap_m2 must be >= 0, got -0.0029");
  j = sample1_json();
  j["Ai_m2"] = 0;
  expect_usage_error("simulate --params " + params_file(j) + " --amplitude-mm 1 --freq-hz 10",
                     "Ai_m2 must be > 0, got 0");
}

TEST(CliSimulate, NaNAndBrokenJson) {
  test::scratch_dir();
  const auto path = test::test_dir() / "nan.json";
  test::write_file(path, R"({"kr_n_per_m": NaN})");
  expect_usage_error("simulate --params " + path.string() + " --amplitude-mm 1 --freq-hz 10",
                     "nan.json is not valid JSON");
  auto j = sample1_json();
  j["kr_n_per_m"] = "217840";
  expect_usage_error("simulate --params " + params_file(j) + " --amplitude-mm 1 --freq-hz 10",
                     "kr_n_per_m must be a number");
  j = sample1_json();
  j["Ku"] = 1;
  expect_usage_error("simulate --params " + params_file(j) + " --amplitude-mm 1 --freq-hz 10",
                     "unknown key 'Ku'");
}

TEST(CliSimulate, BadRangeSyntax) {
  test::scratch_dir();
  const std::string base = "simulate --preset sample1 --amplitude-mm 1 --freq-hz ";
  expect_usage_error(base + "10:x:1", "--freq-hz HI: 'x' is not a number");
  expect_usage_error(base + "10:20", "is not a range LO:HI:STEP");
  expect_usage_error(base + "10:20:0", "STEP must be positive");
  expect_usage_error(base + "20:10:1", "HI must not be below LO");
  expect_usage_error(base + "-5:10:1", "frequencies must be positive");
  expect_usage_error(base + "1:1e9:1e-3", "more than a million points");
  expect_usage_error("simulate --preset sample1 --amplitude-mm 1,,2 --freq-hz 10",
                     "--amplitude-mm: '' is not a number");
  expect_usage_error("simulate --preset sample1 --amplitude-mm -1 --freq-hz 10",
                     "amplitudes must be positive");
  expect_usage_error("simulate --preset sample1 --amplitude-mm nan --freq-hz 10", "not finite");
}

TEST(CliSimulate, BadArguments) {
  test::scratch_dir();
  expect_usage_error("simulate --preset sample1 --freq-hz 10",
                     "missing required option --amplitude-mm");
  expect_usage_error("simulate --amplitude-mm 1 --freq-hz 10",
                     "missing --params P.json or --preset NAME");
  expect_usage_error("simulate --preset sample1 --params x.json --amplitude-mm 1 --freq-hz 10",
                     "either --params or --preset");
  expect_usage_error("simulate --preset nope --amplitude-mm 1 --freq-hz 10",
                     "no preset named 'nope'");
  expect_usage_error("simulate --preset sample1 --amplitude-mm 1 --freq-hz 10 --method exact",
                     "--method must be equivalent-linear or time-domain");
  expect_usage_error("simulate --preset sample1 --amplitude-mm 1 --freq-hz 10 --colour red",
                     "unknown option --colour");
  expect_usage_error("simulate --preset sample1 --amplitude-mm",
                     "option --amplitude-mm needs a value");
  expect_usage_error("simulate --params /nonexistent/P.json --amplitude-mm 1 --freq-hz 10",
                     "cannot open params file /nonexistent/P.json");
  expect_usage_error("frobnicate", "unknown command 'frobnicate'");
}

TEST(CliSimulate, EffectsFromTheParamsFile) {
  test::scratch_dir();
  auto j = sample1_json();
  j["effects"] = {{"drive_point_mass", {{"mr_kg", 0.03}}}};
  const auto with_mass =
      run_hem("simulate --params " + params_file(j) + " --amplitude-mm 0.1 --freq-hz 100:200:100");
  const auto without =
      run_hem("simulate --preset sample1 --amplitude-mm 0.1 --freq-hz 100:200:100");
  ASSERT_EQ(with_mass.exit_code, 0) << with_mass.err;
  const auto a = test::parse_csv_text(with_mass.out);
  const auto b = test::parse_csv_text(without.out);
  ASSERT_EQ(a.size(), 2u);
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double w = 2 * units::kPi * a[i].at("frequency_hz");
    EXPECT_NEAR(a[i].at("k_n_per_mm") - b[i].at("k_n_per_mm"), -0.03 * w * w * 1e-3, 1e-9);
  }
  // A nonlinear effect: the default method takes it through its describing function (the
  // harmonic balance), within that approximation's error of the time domain (< 3 %, as in
  // test_harmonic_balance), and the time domain reports that error.
  j["effects"] = {{"entrained_air", {{"V0_m3", 3e-5}}}};
  const auto file = params_file(j, "air.json");
  const auto fd = run_hem("simulate --params " + file + " --amplitude-mm 1 --freq-hz 10,16,40");
  ASSERT_EQ(fd.exit_code, 0) << fd.err;
  const auto td = run_hem("simulate --params " + file +
                          " --amplitude-mm 1 --freq-hz 10,16,40 --method time-domain");
  ASSERT_EQ(td.exit_code, 0) << td.err;
  const auto f_rows = test::parse_csv_text(fd.out);
  const auto t_rows = test::parse_csv_text(td.out);
  ASSERT_EQ(f_rows.size(), 3u);
  ASSERT_EQ(t_rows.size(), 3u);
  const auto no_air = test::parse_csv_text(
      run_hem("simulate --preset sample1 --amplitude-mm 1 --freq-hz 10,16,40").out);
  for (std::size_t i = 0; i < 3; ++i) {
    const std::complex<double> f(f_rows[i].at("k_n_per_mm"), f_rows[i].at("k2_n_per_mm"));
    const std::complex<double> t(t_rows[i].at("k_n_per_mm"), t_rows[i].at("k2_n_per_mm"));
    const std::complex<double> n(no_air[i].at("k_n_per_mm"), no_air[i].at("k2_n_per_mm"));
    EXPECT_LT(std::abs(f - t) / std::abs(t), 0.03) << i;
    EXPECT_NEAR(t_rows[i].at("describing_function_error_rel"), std::abs(t - f) / std::abs(f), 1e-9)
        << i;
    if (i == 2) {
      EXPECT_LT(f.real(), 0.97 * n.real());  // the air softens the chamber
    }
  }
}

}  // namespace
}  // namespace hem::server
