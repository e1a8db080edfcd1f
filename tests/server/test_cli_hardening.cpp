// Inputs of the attack study (issue 15) through the real `hem` binary: values outside their
// physical range, numbers past the double range, a 100k-deep params file, dwells no estimate can
// take, data the PIM cannot use, and time-domain work beyond the cost budget. Every one must end
// in exit 2 with a message naming what is wrong, never in exit 0 with nan or inf, exit 1 or a
// crash.

#include <cmath>
#include <cstdio>
#include <sstream>

#include "cli_test.hpp"
#include "hem/model/presets.hpp"
#include "hem/support/units.hpp"
#include "hem_server/params_json.hpp"
#include "hem_test.hpp"

namespace hem::server {
namespace {

using test::params_file;
using test::run_hem;
using test::sample1_with;

// Exit 2, nothing on stdout, `needle` in the message.
void expect_refused(const std::string& args, const std::string& needle) {
  const auto r = run_hem(args);
  EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.err;
  EXPECT_TRUE(test::contains(r.err, needle)) << args;
  EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out.substr(0, 400);
}

std::string number(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", value);
  return buffer;
}

// hem-timeseries v1: four periods of a 10 Hz dwell at 32 points a period, displacement
// `y_scale` sin + `y_offset` (mm), force `f_scale` sin(+ 30 deg) (N).
std::string timeseries(double y_scale, double f_scale, double y_offset = 0) {
  std::string text =
      "# hem-timeseries v1\namplitude_mm,frequency_hz,time_s,displacement_mm,force_n\n";
  for (int k = 0; k < 128; ++k) {
    const double t = k / 320.0;
    const double phase = 20 * units::kPi * t;
    text += "0.4,10," + number(t) + "," + number(y_offset + y_scale * std::sin(phase)) + "," +
            number(f_scale * std::sin(phase + 0.5)) + "\n";
  }
  return text;
}

TEST(CliHardening, ADeeplyNestedParamsFileIsRefused) {
  // It crashed hem with SIGSEGV: the value was quoted in the message by a recursive dump.
  const auto path = test::scratch_dir() / "deep.json";
  test::write_file(
      path, R"({"kr_n_per_m": )" + std::string(100000, '[') + std::string(100000, ']') + "}");
  expect_refused("simulate --params " + path.string() + " --amplitude-mm 1 --freq-hz 10",
                 path.string() + " nests deeper than 64 levels");
}

TEST(CliHardening, GeometryOutsideItsRangeIsRefusedByKey) {
  test::scratch_dir();
  const std::string grid = " --amplitude-mm 1 --freq-hz 10";
  expect_refused("simulate --params " + params_file(sample1_with("Ai_m2", -1)) + grid,
                 "Ai_m2 must be > 0, got -1");
  expect_refused("simulate --params " + params_file(sample1_with("rho_kg_per_m3", 0)) + grid,
                 "rho_kg_per_m3 must be > 0, got 0");
  expect_refused("simulate --params " + params_file(sample1_with("Df", -2.74)) + grid,
                 "Df must be >= 0, got -2.74");
}

TEST(CliHardening, ParametersPastTheDoubleRangeAreRefused) {
  test::scratch_dir();
  const std::string grid = " --amplitude-mm 1 --freq-hz 10";
  // Each value is in range, yet wn, C or E overflow. Unchecked, rho = 1e-310 and Ap = 1e300
  // ended in "internal error: no damping and excitation at resonance" (exit 1); di = 1e-160 gave
  // a K* computed through inf.
  expect_refused("simulate --params " + params_file(sample1_with("rho_kg_per_m3", 1e-310)) + grid,
                 "outside the range the model can compute: wn = sqrt(Ai (Ku + Kl) / (rho li)) is "
                 "inf");
  expect_refused("simulate --params " + params_file(sample1_with("di_m", 1e-160)) + grid,
                 "C = 32 mu / (rho di^2) is inf");
  for (const char* method : {"equivalent-linear", "time-domain"}) {
    expect_refused("simulate --params " + params_file(sample1_with("Ap_m2", 1e300)) + grid +
                       " --method " + method,
                   "outside the range the model can compute: E = Ap Ku / (Ai (Ku + Kl)) is inf");
  }
}

TEST(CliHardening, TimeDomainWorkIsBudgeted) {
  test::scratch_dir();
  // A 10 um track: 3.3e5 RK4 steps a period at 10 Hz. It ran for many seconds a point.
  const auto narrow = params_file(sample1_with("di_m", 1e-5));
  // Refused on the estimate of the whole run's steps, before the first dwell is integrated.
  expect_refused(
      "simulate --params " + narrow + " --amplitude-mm 0.4,1 --freq-hz 2:50:2 --method time-domain",
      "integration steps; the limit is 2e+08 (fewer points, or --method "
      "equivalent-linear)");
  expect_refused("rig --params " + narrow, "integration steps; the limit is 2e+08 (fewer dwells");
  // The limit is an option; the same run fits in a larger one.
  expect_refused(
      "simulate --preset sample1 --amplitude-mm 1 --freq-hz 10:20:1 --method time-domain "
      "--max-steps 1e5",
      "the limit is 1e+05");
  const auto r = run_hem(
      "simulate --preset sample1 --amplitude-mm 1 --freq-hz 16 --method time-domain "
      "--max-steps 1e6");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  expect_refused("simulate --preset sample1 --amplitude-mm 1 --freq-hz 16 --max-steps 0",
                 "--max-steps must be at least 1");
}

TEST(CliHardening, FrfRefusesDwellsWithoutAFiniteEstimate) {
  const auto dir = test::scratch_dir();
  struct Case {
    const char* name;
    std::string text;
    const char* message;
  };
  const Case cases[] = {
      // A displacement that sits still at 0.4 mm: K* was the force over a round-off residue.
      {"constant", timeseries(0, 100, 0.4), "the displacement has no component at the frequency"},
      // A stiffness of 1e303 N/m times its variance: the uncertainty was printed as nan.
      {"tiny", timeseries(1e-300, 100), "is not a finite number"},
      // Squares of 1e200 overflow: the uncertainties and the THD were inf.
      {"huge", timeseries(0.4, 1e200), "is not a finite number"},
  };
  for (const auto& c : cases) {
    const auto path = dir / (std::string(c.name) + ".csv");
    test::write_file(path, c.text);
    expect_refused("frf " + path.string(), c.message);
  }
  // The same dwell at ordinary scale is estimated: k' of a 30 deg phase lead, 100 N / 0.4 mm.
  test::write_file(dir / "good.csv", timeseries(0.4, 100));
  const auto r = run_hem("frf " + (dir / "good.csv").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto rows = test::parse_csv_text(r.out);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_NEAR(rows[0].at("k2_n_per_mm"), 250 * std::sin(0.5), 1e-9);
}

// hem-frf v1 of sample1's model at 0.4..1 mm, 2..50 Hz with column `column` (2: k, 3: k') of
// every row x replaced by factor x + offset (N/mm).
std::string frf_with(int column, double factor, double offset) {
  const auto r = run_hem("simulate --preset sample1 --amplitude-mm 0.4,0.6,0.8,1 --freq-hz 2:50:2");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  std::string out;
  std::istringstream in(r.out);
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#' || line.rfind("amplitude_mm", 0) == 0) {
      out += line + "\n";
      continue;
    }
    std::vector<std::string> cells;
    std::stringstream fields(line);
    for (std::string cell; std::getline(fields, cell, ',');)
      cells.push_back(cell);
    auto& cell = cells.at(static_cast<std::size_t>(column));
    cell = number(factor * std::stod(cell) + offset);
    for (std::size_t i = 0; i < cells.size(); ++i)
      out += (i ? "," : "") + cells[i];
    out += "\n";
  }
  return out;
}

TEST(CliHardening, DataThePimCannotTakeIsTheDatasProblem) {
  // These ended in "internal error" and exit 1: the PIM's NumericalFailure is the data's.
  const auto dir = test::scratch_dir();
  const auto geometry = params_file({{"Ai_m2", 5.69e-5},
                                     {"li_m", 0.21659},
                                     {"di_m", 7.98e-3},
                                     {"rho_kg_per_m3", 980},
                                     {"mu_pa_s", 0.02}},
                                    "G.json");
  struct Case {
    const char* name;
    int column;
    double factor, offset;
    const char* message;
  };
  const Case cases[] = {
      {"k2_negative", 3, 0, -1.0,
       "cannot identify: Df: k' at fn (-1 N/mm) is not above wn br: no hydraulic loss"},
      {"k2_zero", 3, 0, 0.0, "cannot identify: Df: k' at fn (0 N/mm) is not above wn br"},
      {"k2_huge", 3, 0, 1e300, "is above what the track's laminar friction alone gives"},
      {"k_negative", 2, -1, 0.0, "cannot identify: k_inf (-593.4 N/mm) is not above kr"},
  };
  for (const auto& c : cases) {
    const auto data = dir / (std::string(c.name) + ".csv");
    test::write_file(data, frf_with(c.column, c.factor, c.offset));
    expect_refused("identify " + data.string() + " --geometry " + geometry,
                   data.string() + ": cannot identify: ");
    expect_refused("identify " + data.string() + " --geometry " + geometry + " --json", c.message);
    // The fixed points of such data are a result (few or none), never nan.
    const auto r = run_hem("fixed-points " + data.string() + " --json");
    EXPECT_EQ(r.exit_code, 0) << c.name << ": " << r.err;
    EXPECT_EQ(r.out.find("nan"), std::string::npos) << c.name;
    EXPECT_EQ(r.out.find("inf"), std::string::npos) << c.name;
  }
}

}  // namespace
}  // namespace hem::server
