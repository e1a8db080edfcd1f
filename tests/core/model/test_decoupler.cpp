// The decoupler (docs/effects.md `decoupler`) in the time-domain model: the presets of the paper's
// types 2 and 3 against the numbers it prints (issue 17), the cage seating the membrane at large
// amplitude only, and the solver on the membrane's contact with its cage: every dwell settles,
// nothing is NaN, and the step is converged.

#include <algorithm>
#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include "decoupler_case2.hpp"
#include "hem/model/presets.hpp"
#include "hem/model/time_domain.hpp"
#include "hem/support/units.hpp"
#include "hem_test.hpp"

namespace hem {
namespace {

using test::near_rel;
using test::paper;
using units::mm_to_m;
using json = nlohmann::json;

// Issue 17's acceptance: the presets meet the numbers the paper prints for its types 2 and 3
// (tests/data/fan-lu-2007.json), each computed as decoupler_case2.hpp does (the time-domain
// model at the two Case 2 amplitudes, their mean, on the Case 2 grid): the second minimum and
// the second peak of K within 4 % in value and 6 Hz in frequency, the mean within 4 %.
struct PaperNumber {
  const char* what;
  double model, paper, tolerance;
};
void expect_met(const std::string& type, const std::vector<PaperNumber>& numbers) {
  for (const auto& n : numbers) {
    std::cout << "[ " << type << " ] " << n.what << ": " << n.model << " (paper " << n.paper
              << ", tolerance " << n.tolerance << ")\n";
    EXPECT_NEAR(n.model, n.paper, n.tolerance) << type << ", " << n.what;
  }
}
std::vector<PaperNumber> extrema(const test::DecouplerCase2& c, const json& min, const json& peak) {
  const double min_k = min["value_n_per_mm"], peak_k = peak["value_n_per_mm"];
  return {{"second minimum of K, N/mm", c.second_min.value, min_k, 0.04 * min_k},
          {"its frequency, Hz", c.second_min.f_hz, min["frequency_hz"].get<double>(), 6.0},
          {"second peak of K, N/mm", c.second_peak.value, peak_k, 0.04 * peak_k},
          {"its frequency, Hz", c.second_peak.f_hz, peak["frequency_hz"].get<double>(), 6.0}};
}

TEST(Decoupler, TypeTwoPresetMeetsThePapersNumbers) {
  const auto& measured = paper()["measured"];
  const auto& p = preset("track-decoupler").params;
  const auto model = test::time_domain_model(p);
  const auto c = test::decoupler_case2(model);
  EXPECT_TRUE(c.converged);
  EXPECT_TRUE(c.peak_inside);  // a true peak, not the grid's end
  auto numbers =
      extrema(c, measured["type2_second_min_modulus"], measured["type2_second_peak_modulus"]);
  const double mean = measured["type2_mean_modulus_below_160hz_n_per_mm"];
  numbers.push_back({"mean K below 160 Hz, N/mm", c.mean_below_160_n_per_mm, mean, 0.04 * mean});
  // The Case 1 peak loss angle fixed the cage's gap (presets.cpp): met to a degree.
  const double phi = measured["type2_peak_loss_angle_deg"];
  numbers.push_back(
      {"Case 1 peak loss angle, deg", test::case1_peak_loss_angle(model).value, phi, 1.0});
  expect_met("type 2", numbers);
  // Rd = K / Kr, the main rubber's dynamic stiffness modulus (Section 2.2.1: Kr = 225.17 N/mm,
  // here 789.11 / 3.50 = 225.5; not its static stiffness krs = 149.72 N/mm): the peak's Rd
  // follows from the peak (and the mean's 1.15 from the mean), nothing more to fit.
  const double kr_modulus = measured["rubber_modulus_Kr_n_per_mm"].get<double>();
  EXPECT_NEAR(measured["type2_second_peak_modulus"]["value_n_per_mm"].get<double>() /
                  measured["type2_second_peak_modulus"]["Rd"].get<double>(),
              kr_modulus, 0.005 * kr_modulus);  // the paper's Rd is K over Kr
  EXPECT_NEAR(c.second_peak.value / kr_modulus, 3.50, 0.04 * 3.50);
  EXPECT_NEAR(c.mean_below_160_n_per_mm / kr_modulus,
              measured["type2_Rd_below_160hz"].get<double>(), 0.05);
}

TEST(Decoupler, TypeThreePresetMeetsThePapersNumbers) {
  const auto& measured = paper()["measured"];
  const auto& p = preset("track-decoupler-plate").params;
  const auto c = test::decoupler_case2(test::time_domain_model(p));
  EXPECT_TRUE(c.converged);
  EXPECT_TRUE(c.peak_inside);
  auto numbers =
      extrema(c, measured["type3_second_min_modulus"], measured["type3_second_peak_modulus"]);
  const double mean = measured["type3_mean_modulus_n_per_mm"];
  numbers.push_back({"mean K over 20-200 Hz, N/mm", c.mean_n_per_mm, mean, 0.04 * mean});
  expect_met("type 3", numbers);
  // The plate flattens the peak: the spread of K over the Case 2 grid is the paper's order
  // (its sd 29.90 N/mm; the model's 5 Hz grid and the paper's finer one differ).
  std::cout << "[ type 3 ] sd of K " << c.sd_n_per_mm << " N/mm (paper "
            << measured["type3_modulus_sd"] << ")\n";
  EXPECT_NEAR(c.sd_n_per_mm, measured["type3_modulus_sd"].get<double>(), 10.0);
#if !HEM_TESTS_SANITIZED  // type 2 runs the same code under the sanitizers
  // The paper prints no Case 1 peak loss angle for type 3: the model's is a prediction, the
  // number docs/decoupler.md's table gives (it said 45.3 degrees of the rigid preset before).
  const auto phi = test::case1_peak_loss_angle(test::time_domain_model(p));
  std::cout << "[ type 3 ] Case 1 peak loss angle " << phi.value << " deg at " << phi.f_hz
            << " Hz\n";
  EXPECT_NEAR(phi.value, 41.4, 0.3);
#endif
}

TEST(Decoupler, TheCageSeatsTheMembraneAtLargeAmplitudeOnly) {
  // At the Case 2 amplitudes the membrane never reaches its cage: without one (a gap of a
  // metre) K* is the same to 1e-9. At 1 mm near the track's resonance it is pressed into it:
  // the cage raises the loss angle there by more than 10 degrees.
  const auto& p = preset("track-decoupler").params;
  MountParams free = p;
  free.effects.decoupler->gap_m = 1.0;
  for (const double f : {130.0, 180.0}) {
    const auto caged = simulate_dwell(p, f, mm_to_m(0.1));
    const auto uncaged = simulate_dwell(free, f, mm_to_m(0.1));
    EXPECT_TRUE(near_rel(caged.stiffness_n_per_m, uncaged.stiffness_n_per_m, 1e-9)) << f << " Hz";
  }
  const auto seated = simulate_dwell(p, 9, mm_to_m(1.0));
  const auto unseated = simulate_dwell(free, 9, mm_to_m(1.0));
  const auto angle = [](const TimeDomainResult& r) {
    return std::arg(r.stiffness_n_per_m) * 180 / units::kPi;
  };
  std::cout << "[ type 2 at 9 Hz, 1 mm ] loss angle " << angle(seated) << " deg, without a cage "
            << angle(unseated) << "\n";
  EXPECT_GT(angle(seated), angle(unseated) + 10.0);
  // The membrane's impacts show in the force's odd harmonics there, and not at Case 2.
  EXPECT_GT(seated.total_harmonic_distortion, 0.01);
  EXPECT_LT(simulate_dwell(p, 180, mm_to_m(0.1)).total_harmonic_distortion, 1e-4);
}

TEST(Decoupler, HalvingTheStepChangesKStarBelow1e4) {
  const struct {
    const char* preset;
    double f_hz, a_mm;
  } cases[] = {{"track-decoupler", 130, 0.05}, {"track-decoupler", 180, 0.05},
               {"track-decoupler", 60, 0.1},   {"track-decoupler", 40, 0.4},
               {"track-decoupler", 16, 1.0},   {"track-decoupler-plate", 170, 0.05}};
  TimeDomainOptions fine;
  fine.min_steps_per_period *= 2;
  fine.min_steps_per_natural_period *= 2;
  fine.min_steps_per_contact_period *= 2;
  for (const auto& c : cases) {
    SCOPED_TRACE(std::string(c.preset) + " " + std::to_string(c.f_hz) + " Hz");
    const auto& p = preset(c.preset).params;
    const auto coarse = simulate_dwell(p, c.f_hz, mm_to_m(c.a_mm));
    const auto halved = simulate_dwell(p, c.f_hz, mm_to_m(c.a_mm), fine);
    ASSERT_TRUE(coarse.summary.converged) << coarse.summary.message;
    ASSERT_TRUE(halved.summary.converged) << halved.summary.message;
    EXPECT_GE(halved.summary.steps_per_period, 2 * coarse.summary.steps_per_period - 32);
    EXPECT_TRUE(near_rel(coarse.stiffness_n_per_m, halved.stiffness_n_per_m, 1e-4));
  }
}

TEST(Decoupler, SharpContactLawIsCloseToTheSmoothedOne) {
  // The contact is switched on over 10 % of the gap by default (a C2 ramp); the sharp
  // piecewise-linear law of docs/effects.md still settles and gives nearly the same K*.
  TimeDomainOptions sharp;
  sharp.decoupler_contact_smoothing = 0;
  const auto& p = preset("track-decoupler").params;
  for (const auto& [f, a] : {std::pair{40.0, 0.4}, std::pair{180.0, 0.05}}) {
    SCOPED_TRACE(std::to_string(f) + " Hz");
    const auto smooth = simulate_dwell(p, f, mm_to_m(a));
    const auto kink = simulate_dwell(p, f, mm_to_m(a), sharp);
    EXPECT_TRUE(kink.summary.converged) << kink.summary.message;
    EXPECT_TRUE(near_rel(kink.stiffness_n_per_m, smooth.stiffness_n_per_m, 0.03));
  }
  TimeDomainOptions bad;
  bad.decoupler_contact_smoothing = 1.5;
  EXPECT_THROW((void)simulate_dwell(p, 100, mm_to_m(0.05), bad), InvalidInput);
}

}  // namespace
}  // namespace hem
