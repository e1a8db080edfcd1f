#include "hem/model/time_domain.hpp"

#include <cmath>
#include <iostream>

#include "hem/model/equivalent_linear.hpp"
#include "hem/model/presets.hpp"
#include "hem/support/error.hpp"
#include "hem/support/units.hpp"
#include "hem_test.hpp"

namespace hem {
namespace {

using test::near_rel;
using units::mm_to_m;

using test::sample1;

// The reference (v2) is an independent RK4 calculation of Eqs. 16-17 whose fundamental is taken
// over 32 whole periods, as hem takes it. (Its first version summed the sample at t = 32 T as
// well, which biased k' alone by (2/1024) f(0)/Y1, and the test had to rebuild that estimator.)
TEST(TimeDomain, MatchesTheIndependentReference) {
  const auto reference = test::read_reference_csv("reference-timedomain-sample1-v2.csv");
  ASSERT_EQ(reference.rows.size(), 22u);
  double worst = 0;
  for (const auto& row : reference.rows) {
    const double f = row.at("frequency_hz");
    const double a = mm_to_m(row.at("amplitude_mm"));
    SCOPED_TRACE(std::to_string(f) + " Hz, " + std::to_string(a) + " m");
    const std::complex<double> expected(row.at("k_n_per_mm") * 1e3, row.at("k2_n_per_mm") * 1e3);
    const auto result = simulate_dwell(sample1(), f, a);
    ASSERT_TRUE(result.summary.converged) << result.summary.message;
    // The same physics on other grids: both fundamentals from 32 samples a period carry the
    // aliases of harmonics 31 and 33, and the reference rounds to 10 digits.
    const double error = std::abs(result.stiffness_n_per_m - expected) / std::abs(expected);
    EXPECT_LT(error, 5e-7);
    worst = std::max(worst, error);
  }
  std::cout << "[ reference ] K* within " << worst << " of |K*| over 22 points\n";
}

TEST(TimeDomain, HalvingTheStepChangesKStarBelowOnePpm) {
  const struct {
    double f_hz, a_mm;
  } points[] = {{2, 0.4}, {10, 1.0}, {14, 1.0}, {16, 1.0}, {16.5, 0.4}, {24, 0.8}, {120, 0.05}};
  for (const auto& pt : points) {
    TimeDomainOptions fine;
    fine.min_steps_per_period *= 2;
    fine.min_steps_per_natural_period *= 2;
    const auto coarse_k = simulate_dwell(sample1(), pt.f_hz, mm_to_m(pt.a_mm)).stiffness_n_per_m;
    const auto fine_k =
        simulate_dwell(sample1(), pt.f_hz, mm_to_m(pt.a_mm), fine).stiffness_n_per_m;
    EXPECT_TRUE(near_rel(coarse_k, fine_k, 1e-6)) << pt.f_hz << " Hz " << pt.a_mm << " mm";
  }
}

TEST(TimeDomain, ShootingFindsTheStateThatMarchingSettlesTo) {
  const struct {
    double f_hz, a_mm;
    bool lightly_damped;
  } points[] = {{8, 1.0, false}, {16, 1.0, false}, {40, 0.1, true}, {120, 0.05, true}};
  for (const auto& pt : points) {
    TimeDomainOptions marching;
    marching.shooting = false;
    marching.settle_tolerance_rel = 1e-12;
    const auto marched = simulate_dwell(sample1(), pt.f_hz, mm_to_m(pt.a_mm), marching);
    const auto shot = simulate_dwell(sample1(), pt.f_hz, mm_to_m(pt.a_mm));
    ASSERT_TRUE(marched.summary.converged) << marched.summary.message;
    ASSERT_TRUE(shot.summary.converged) << shot.summary.message;
    EXPECT_LT(shot.summary.settle_periods, 20) << shot.summary.message;
    EXPECT_LT(shot.summary.settle_change_rel, 1e-10);
    // Where the track is lightly damped, marching needs tens of periods more.
    if (pt.lightly_damped) {
      EXPECT_GT(marched.summary.settle_periods, 5 * shot.summary.settle_periods);
    }
    EXPECT_TRUE(near_rel(shot.stiffness_n_per_m, marched.stiffness_n_per_m, 1e-11))
        << pt.f_hz << " Hz";
  }
}

TEST(TimeDomain, DescribingFunctionIsExactAwayFromResonance) {
  const auto& p = sample1();
  const EquivalentLinearModel linear(p);
  const double fn = natural_frequency_hz(p);
  double worst = 0;
  struct {
    double error = 0, f = 0, a = 0;
  } largest;
  const auto check = [&](double f, double a_mm) {
    const auto td = simulate_dwell(p, f, mm_to_m(a_mm)).stiffness_n_per_m;
    const auto el = linear.stiffness(f, mm_to_m(a_mm));
    const double error = std::abs(td - el) / std::abs(el);
    if (error > largest.error) largest = {error, f, a_mm};
    return error;
  };
  // The paper's Table 3 protocol. Case 1: 2-50 Hz step 2 at 0.4-1.0 mm. Below resonance the
  // fluid still moves tens of mm at these amplitudes, and |K*| dips towards the anti-resonance
  // near 10 Hz, so the relative error is below 0.1 % only under fn / 4 (measured, and printed).
  double below_half_fn = 0;
  for (double a : {0.4, 0.6, 0.8, 1.0}) {
    for (double f = 2; f <= 50; f += 2) {
      const double error = check(f, a);
      if (f < 0.25 * fn || f > 2 * fn) {
        EXPECT_LT(error, 1e-3) << f << " Hz " << a << " mm";
        worst = std::max(worst, error);
      } else if (f < 0.5 * fn) {
        below_half_fn = std::max(below_half_fn, error);
      }
    }
  }
  std::cout << "[ describing function ] between fn/4 and fn/2 (Case 1): at most "
            << below_half_fn * 100 << " %\n";
  // Case 2: 20-200 Hz step 5 at 0.05 and 0.1 mm.
  for (double a : {0.05, 0.1}) {
    for (double f = 20; f <= 200; f += 5)
      EXPECT_LT(check(f, a), 1e-3) << f << " Hz " << a << " mm";
  }
  std::cout << "[ describing function ] away from resonance at most " << worst * 100
            << " % (f < fn/4 or f > 2 fn, and all of Case 2); largest over Table 3: "
            << largest.error * 100 << " % at " << largest.f << " Hz, " << largest.a << " mm\n";
  // Near resonance at the largest amplitude the quadratic loss is far from sinusoidal; an
  // independent calculation puts the difference near 1.4 % at 16 Hz, 1 mm.
  const double at_16 = check(16, 1.0);
  EXPECT_NEAR(at_16, 0.0149, 0.0015);
  EXPECT_GT(largest.error, 0.01);
  EXPECT_LT(largest.error, 0.025);
  EXPECT_EQ(largest.a, 1.0);
  EXPECT_GE(largest.f, 12);
  EXPECT_LE(largest.f, 18);
}

TEST(TimeDomain, QuadraticLossMakesOddHarmonicsOnly) {
  const auto r = simulate_dwell(sample1(), 14, mm_to_m(1.0));
  ASSERT_GE(r.force_harmonics.size(), 3u);
  EXPECT_GT(r.total_harmonic_distortion, 5e-3);
  EXPECT_LT(std::abs(r.force_harmonics[1]), 1e-9 * std::abs(r.force_harmonics[0]));
  EXPECT_GT(std::abs(r.force_harmonics[2]), 1e-3 * std::abs(r.force_harmonics[0]));
  // Small amplitude, high band: practically linear.
  EXPECT_LT(simulate_dwell(sample1(), 150, mm_to_m(0.05)).total_harmonic_distortion, 1e-5);
}

TEST(TimeDomain, RecordsThePapersSamplingPlan) {
  TimeDomainOptions options;
  options.keep_signals = true;
  const auto r = simulate_dwell(sample1(), 10, mm_to_m(0.4), options);
  ASSERT_EQ(r.signals.time_s.size(), 32u * 32u);
  EXPECT_NEAR(r.signals.time_s[1] - r.signals.time_s[0], 1.0 / (10 * 32), 1e-15);
  EXPECT_NEAR(r.signals.displacement_m[8], mm_to_m(0.4), 1e-15);  // a quarter period: the crest
  EXPECT_EQ(r.summary.steps_per_period % 32, 0);
}

TEST(TimeDomain, RubberOnlyMountIsExact) {
  const auto& p = preset("rubber").params;
  const auto r = simulate_dwell(p, 30, mm_to_m(0.4));
  EXPECT_TRUE(near_rel(r.stiffness_n_per_m,
                       {p.kr_n_per_m, units::hz_to_rad_per_s(30) * p.br_ns_per_m}, 1e-12));
}

TEST(TimeDomain, LowFrequencyStepFollowsTheTrack) {
  // The orifice's fluid resonates near 155 Hz: at 2 Hz the step is set by the fluid.
  const auto r = simulate_dwell(preset("orifice-785").params, 2, mm_to_m(0.4));
  EXPECT_GE(r.summary.steps_per_period, 128 * 155 / 2);
  EXPECT_TRUE(r.summary.converged) << r.summary.message;
}

TEST(TimeDomain, RejectsBadInput) {
  EXPECT_THROW((void)simulate_dwell(sample1(), 0, 1e-3), InvalidInput);
  EXPECT_THROW((void)simulate_dwell(sample1(), 10, -1e-3), InvalidInput);
  EXPECT_THROW((void)simulate_dwell(sample1(), 10, 0), InvalidInput);
  TimeDomainOptions options;
  options.recorded_periods = 0;
  EXPECT_THROW((void)simulate_dwell(sample1(), 10, 1e-3, options), InvalidInput);
  MountParams bad = sample1();
  bad.rho_kg_per_m3 = std::nan("");
  EXPECT_THROW((void)simulate_dwell(bad, 10, 1e-3), InvalidInput);
}

}  // namespace
}  // namespace hem
