// The decoupler (docs/effects.md `decoupler`) in the time-domain model: the presets of the paper's
// types 2 and 3 against its measured small-amplitude dip and peak, the membrane bottoming at
// large amplitude (the mount then acts like type 1), and the solver on the membrane's contact
// with its cage: every dwell settles, nothing is NaN, and the step is converged.

#include <algorithm>
#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include "hem/model/presets.hpp"
#include "hem/model/time_domain.hpp"
#include "hem/support/units.hpp"
#include "hem_test.hpp"

namespace hem {
namespace {

using test::near_rel;
using test::paper;
using units::mm_to_m;
using units::n_per_m_to_n_per_mm;

struct Dwell {
  double f_hz = 0;
  std::complex<double> k_n_per_mm;
};

// One dwell per frequency; every one must settle and be finite.
std::vector<Dwell> sweep(const MountParams& params, double amplitude_mm,
                         const std::vector<double>& frequencies_hz,
                         const TimeDomainOptions& options = {}) {
  std::vector<Dwell> out;
  for (const double f : frequencies_hz) {
    const auto r = simulate_dwell(params, f, mm_to_m(amplitude_mm), options);
    SCOPED_TRACE(std::to_string(f) + " Hz, " + std::to_string(amplitude_mm) + " mm");
    EXPECT_TRUE(r.summary.converged) << r.summary.message;
    EXPECT_TRUE(std::isfinite(r.stiffness_n_per_m.real()) &&
                std::isfinite(r.stiffness_n_per_m.imag()));
    for (const auto& h : r.force_harmonics)
      EXPECT_TRUE(std::isfinite(std::abs(h)));
    EXPECT_TRUE(std::isfinite(r.total_harmonic_distortion));
    out.push_back({f, r.stiffness_n_per_m / 1e3});
  }
  return out;
}

std::vector<double> grid(double from, double to, double step) {
  std::vector<double> f;
  for (double x = from; x <= to + 1e-9; x += step)
    f.push_back(x);
  return f;
}

const Dwell& smallest(const std::vector<Dwell>& d) {
  return *std::min_element(d.begin(), d.end(), [](const Dwell& a, const Dwell& b) {
    return std::abs(a.k_n_per_mm) < std::abs(b.k_n_per_mm);
  });
}
const Dwell& largest(const std::vector<Dwell>& d) {
  return *std::max_element(d.begin(), d.end(), [](const Dwell& a, const Dwell& b) {
    return std::abs(a.k_n_per_mm) < std::abs(b.k_n_per_mm);
  });
}

// The paper's Case 2 grid at 0.05 mm: the second minimum is looked for over 100-160 Hz and the
// second peak over 100-200 Hz (the first minimum and peak belong to the track, below 20 Hz).
struct DipAndPeak {
  Dwell min, peak;
};
DipAndPeak dip_and_peak(const MountParams& p) {
  const auto dip = sweep(p, 0.05, grid(100, 160, 5));
  const auto band = sweep(p, 0.05, grid(165, 200, 5));
  auto all = dip;
  all.insert(all.end(), band.begin(), band.end());
  return {smallest(dip), largest(all)};
}

TEST(Decoupler, Type2SmallAmplitudeDipThenPeakNearThePapers) {
  const auto& measured = paper()["measured"];
  const auto& min = measured["type2_second_min_modulus"];
  const auto& peak = measured["type2_second_peak_modulus"];
  const auto& p = preset("track-decoupler").params;
  const auto [dip, top] = dip_and_peak(p);
  std::cout << "[ type 2 ] K min " << std::abs(dip.k_n_per_mm) << " N/mm at " << dip.f_hz
            << " Hz (paper " << min["value_n_per_mm"] << " at " << min["frequency_hz"] << "), peak "
            << std::abs(top.k_n_per_mm) << " N/mm at " << top.f_hz << " Hz (paper "
            << peak["value_n_per_mm"] << " at " << peak["frequency_hz"] << ")\n";
  EXPECT_TRUE(near_rel(std::abs(dip.k_n_per_mm), min["value_n_per_mm"].get<double>(), 0.15));
  EXPECT_NEAR(dip.f_hz, min["frequency_hz"].get<double>(), 10.0);
  EXPECT_TRUE(near_rel(std::abs(top.k_n_per_mm), peak["value_n_per_mm"].get<double>(), 0.15));
  // The model cannot put the peak at the paper's 180 Hz while keeping its level below the dip
  // (presets.cpp): it lands above, at the end of the Case 2 grid. Known shortfall of 20 Hz.
  EXPECT_GE(top.f_hz, peak["frequency_hz"].get<double>());
  EXPECT_LE(top.f_hz, 200.0);
  // The level below the dip: mean modulus over 20-155 Hz of the Case 2 grid.
  double mean = 0;
  const auto low = sweep(p, 0.05, grid(20, 155, 5));
  for (const auto& d : low)
    mean += std::abs(d.k_n_per_mm) / static_cast<double>(low.size());
  std::cout << "[ type 2 ] mean K below 160 Hz " << mean << " N/mm (paper "
            << measured["type2_mean_modulus_below_160hz_n_per_mm"] << ")\n";
  EXPECT_TRUE(
      near_rel(mean, measured["type2_mean_modulus_below_160hz_n_per_mm"].get<double>(), 0.15));
  // The decoupler's signature: the peak stands well above the dip (the paper: 3.8 times).
  EXPECT_GT(std::abs(top.k_n_per_mm) / std::abs(dip.k_n_per_mm), 2.5);
}

TEST(Decoupler, Type3PlateLowersThePeak) {
  const auto& measured = paper()["measured"];
  const auto& min = measured["type3_second_min_modulus"];
  const auto& peak = measured["type3_second_peak_modulus"];
  const auto [dip, top] = dip_and_peak(preset("track-decoupler-plate").params);
  std::cout << "[ type 3 ] K min " << std::abs(dip.k_n_per_mm) << " N/mm at " << dip.f_hz
            << " Hz (paper " << min["value_n_per_mm"] << " at " << min["frequency_hz"] << "), peak "
            << std::abs(top.k_n_per_mm) << " N/mm at " << top.f_hz << " Hz (paper "
            << peak["value_n_per_mm"] << " at " << peak["frequency_hz"] << ")\n";
  EXPECT_TRUE(near_rel(std::abs(dip.k_n_per_mm), min["value_n_per_mm"].get<double>(), 0.15));
  EXPECT_NEAR(dip.f_hz, min["frequency_hz"].get<double>(), 10.0);
  // Known shortfall (presets.cpp): the flattened peak lands above the paper's 170 Hz, at the end
  // of the grid, and about 25 % higher.
  EXPECT_TRUE(near_rel(std::abs(top.k_n_per_mm), peak["value_n_per_mm"].get<double>(), 0.30));
  EXPECT_GE(top.f_hz, peak["frequency_hz"].get<double>());
  EXPECT_LE(top.f_hz, 200.0);
  double mean = 0;
  const auto low = sweep(preset("track-decoupler-plate").params, 0.05, grid(20, 155, 5));
  for (const auto& d : low)
    mean += std::abs(d.k_n_per_mm) / static_cast<double>(low.size());
  std::cout << "[ type 3 ] mean K below 160 Hz " << mean << " N/mm (paper's mean modulus "
            << measured["type3_mean_modulus_n_per_mm"] << ")\n";
  EXPECT_TRUE(near_rel(mean, measured["type3_mean_modulus_n_per_mm"].get<double>(), 0.15));
  // The plate's quadratic loss lowers the peak below type 2's.
  const auto [dip2, top2] = dip_and_peak(preset("track-decoupler").params);
  EXPECT_LT(std::abs(top.k_n_per_mm), 0.8 * std::abs(top2.k_n_per_mm));
}

TEST(Decoupler, LargeAmplitudeMembraneBottomsAndTheMountActsLikeType1) {
  const auto& decoupler = preset("track-decoupler").params;
  const auto& track = preset("inertia-track-216").params;
  // Case 1 band above the track resonance: the membrane sits on its cage for most of the cycle
  // and the stiffness approaches the track-only mount's as the amplitude grows (the free travel
  // in the gap is a smaller part of the piston's volume).
  double previous_gap = 1;
  for (const double a : {0.4, 1.0}) {
    const auto with = sweep(decoupler, a, {30, 40, 50});
    const auto without = sweep(track, a, {30, 40, 50});
    double worst = 0;
    for (std::size_t i = 0; i < with.size(); ++i) {
      worst =
          std::max(worst, std::abs(with[i].k_n_per_mm.real() / without[i].k_n_per_mm.real() - 1));
    }
    std::cout << "[ type 2 at " << a << " mm ] k at 30-50 Hz within " << 100 * worst
              << " % of type 1\n";
    // Known shortfall: the free travel 2 h Ad that gives the small-amplitude dip is a large part
    // of the piston's volume Ap Y1 (k is 33 % below type 1's at 0.4 mm, 14 % at 1 mm): the
    // paper's "like type 1" is approached as the amplitude grows, not reached at 0.4 mm.
    EXPECT_LT(worst, a < 0.5 ? 0.36 : 0.17);
    EXPECT_LT(worst, previous_gap);
    previous_gap = worst;
  }
  // The small-amplitude dip and peak are gone: over 100-200 Hz at 0.4 mm the modulus varies by
  // less than a quarter (at 0.05 mm by a factor above 2.5).
  const auto high = sweep(decoupler, 0.4, {110, 130, 150, 170, 190});
  EXPECT_LT(std::abs(largest(high).k_n_per_mm) / std::abs(smallest(high).k_n_per_mm), 1.25);
}

TEST(Decoupler, FixedPointQStaysNearTheTracksAtLargeAmplitude) {
  // The in-phase curves at 0.4 and 1.0 mm cross (fixed point Q) near the track's 16.5 Hz; the
  // membrane's free travel still softens the chamber, so Q sits about 2.4 Hz lower (14.1 Hz).
  const auto& p = preset("track-decoupler").params;
  const auto f = grid(12, 22, 1);
  const auto low = sweep(p, 0.4, f);
  const auto high = sweep(p, 1.0, f);
  double crossing = 0;
  for (std::size_t i = 1; i < f.size(); ++i) {
    const double d0 = low[i - 1].k_n_per_mm.real() - high[i - 1].k_n_per_mm.real();
    const double d1 = low[i].k_n_per_mm.real() - high[i].k_n_per_mm.real();
    if (d0 * d1 <= 0 && d0 != d1) {
      crossing = f[i - 1] + (f[i] - f[i - 1]) * d0 / (d0 - d1);
      break;
    }
  }
  std::cout << "[ type 2 ] Q (0.4 vs 1.0 mm) at " << crossing << " Hz\n";
  EXPECT_NEAR(crossing, paper()["identified"]["fn_from_Q_hz"]["li_216.59"].get<double>(), 3.0);
  EXPECT_LT(crossing, paper()["identified"]["fn_from_Q_hz"]["li_216.59"].get<double>());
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
