// Fixed points P, Q, R, S, T: found in rig data (time-domain model, 1 % noise, the paper's Case 1
// protocol) against the closed forms and the equivalent-linear model's own crossings, on
// noise-free model curves to the precision of the arithmetic, and the edges (one amplitude,
// non-finite points, noise wiggles where curves coincide).

#include "hem/fixed_points/fixed_points.hpp"

#include <cmath>
#include <iostream>
#include <limits>
#include <vector>

#include "hem/measurement/rig.hpp"
#include "hem/measurement/signal.hpp"
#include "hem/model/equivalent_linear.hpp"
#include "hem/model/presets.hpp"
#include "hem/support/error.hpp"
#include "hem/support/units.hpp"
#include "hem_test.hpp"

namespace hem {
namespace {

using units::mm_to_m;

const std::vector<double> kCase1AmplitudesM{mm_to_m(0.4), mm_to_m(0.6), mm_to_m(0.8), mm_to_m(1.0)};

// Model points on a grid, without uncertainties unless `sigma_rel` (of |K*|) is given.
std::vector<FrfPoint> model_points(const MountParams& params, std::span<const double> amplitudes,
                                   double lo_hz, double hi_hz, double step_hz,
                                   double sigma_rel = 0) {
  const EquivalentLinearModel model(params);
  std::vector<FrfPoint> points;
  const int n = static_cast<int>(std::round((hi_hz - lo_hz) / step_hz));
  for (const double a : amplitudes) {
    for (int i = 0; i <= n; ++i) {
      FrfPoint p;
      p.amplitude_m = a;
      p.frequency_hz = lo_hz + i * step_hz;
      p.stiffness_n_per_m = model.stiffness(p.frequency_hz, a);
      if (sigma_rel > 0) {
        p.k_uncertainty_n_per_m = sigma_rel * std::abs(p.stiffness_n_per_m);
        p.k2_uncertainty_n_per_m = sigma_rel * std::abs(p.stiffness_n_per_m);
      }
      points.push_back(p);
    }
  }
  return points;
}

// FRF points of the virtual rig: the paper's Case 1, 1 % noise on force and displacement.
std::vector<FrfPoint> rig_points(const MountParams& params, std::uint64_t seed) {
  RigOptions options;
  options.noise_rel = 0.01;
  options.seed = seed;
  return estimate_frf(run_rig(params, protocol("case1"), options).dwells);
}

std::vector<FrfPoint> only_amplitudes(std::span<const FrfPoint> points, double a, double b) {
  std::vector<FrfPoint> kept;
  for (const auto& p : points) {
    if (p.amplitude_m == a || p.amplitude_m == b) kept.push_back(p);
  }
  return kept;
}

// The cluster of `candidates` nearest in frequency to `f_hz`.
const FixedPoint& nearest(const std::vector<FixedPoint>& candidates, double f_hz) {
  const FixedPoint* best = &candidates.at(0);
  for (const auto& c : candidates) {
    if (std::abs(c.frequency_hz - f_hz) < std::abs(best->frequency_hz - f_hz)) best = &c;
  }
  return *best;
}

MountParams without_rubber_damping() {
  MountParams p = preset("sample1").params;
  p.br_ns_per_m = 0;
  return p;
}

TEST(FixedPoints, NamesAndValues) {
  for (const Property p : kProperties)
    EXPECT_EQ(property_from_string(to_string(p)), p);
  EXPECT_THROW((void)property_from_string("K2"), InvalidInput);
  EXPECT_EQ(fixed_point_label(Property::modulus), 'P');
  EXPECT_EQ(fixed_point_label(Property::inphase), 'Q');
  EXPECT_EQ(fixed_point_label(Property::loss_angle), 'R');
  EXPECT_EQ(fixed_point_label(Property::quadrature), 'S');
  EXPECT_EQ(fixed_point_label(Property::damping), 'T');
  const std::complex<double> K{3e5, 4e5};
  EXPECT_DOUBLE_EQ(property_value(Property::modulus, K, 10), 5e5);
  EXPECT_DOUBLE_EQ(property_value(Property::inphase, K, 10), 3e5);
  EXPECT_DOUBLE_EQ(property_value(Property::quadrature, K, 10), 4e5);
  EXPECT_DOUBLE_EQ(property_value(Property::loss_angle, K, 10), std::atan2(4.0, 3.0));
  EXPECT_DOUBLE_EQ(property_value(Property::damping, K, 10), 4e5 / (2 * units::kPi * 10));
}

// Noise-free equivalent-linear curves on a dense grid: Q is the closed form to 1e-6 Hz, P too
// for br = 0, and the other crossings are the model's own (predicted_fixed_points).
TEST(FixedPoints, NoiseFreeModelCurvesGiveTheClosedForms) {
  const auto p = without_rubber_damping();
  const auto points = model_points(p, kCase1AmplitudesM, 2, 50, 0.02);
  const auto report = find_fixed_points(points);
  ASSERT_EQ(report.amplitudes_m.size(), 4u);
  ASSERT_FALSE(report.Q.empty()) << report.message;
  EXPECT_EQ(report.Q[0].crossings, 6);
  std::cout << "[ fixed points ] dense noise-free model: Q " << report.Q[0].frequency_hz
            << " Hz (fn " << natural_frequency_hz(p) << "), P " << report.P.at(0).frequency_hz
            << " Hz (closed form " << p_point(p).frequency_hz << ")\n";
  double worst = 0;
  for (const auto& c : report.Q[0].members) {
    worst = std::max(worst, std::abs(c.frequency_hz - natural_frequency_hz(p)));
    EXPECT_NEAR(c.frequency_hz, natural_frequency_hz(p), 1e-6);
    EXPECT_TRUE(test::near_rel(c.value, q_point(p).value, 1e-6));
  }
  for (const auto& c : report.P.at(0).members)
    EXPECT_NEAR(c.frequency_hz, p_point(p).frequency_hz, 1e-5);
  std::cout << "[ fixed points ] dense grid: max |fq - fn| = " << worst << " Hz\n";
  const auto predicted = predicted_fixed_points(p, kCase1AmplitudesM, 2, 50);
  for (const Property property : {Property::loss_angle, Property::quadrature, Property::damping}) {
    ASSERT_EQ(report.of(property).size(), 2u) << to_string(property);
    for (const auto& fp : report.of(property)) {
      const auto& model = nearest(predicted.of(property), fp.frequency_hz);
      EXPECT_NEAR(fp.frequency_hz, model.frequency_hz, 1e-4) << to_string(property);
      EXPECT_NEAR(fp.spread_hz, model.spread_hz, 1e-4) << to_string(property);
    }
  }
  EXPECT_TRUE(test::contains(report.message, "scatter of local fits"));
}

// The paper's 2 Hz grid, noise-free: the local rational fit follows the resonance that a
// polynomial does not (a cubic puts Q 0.3 Hz off there).
TEST(FixedPoints, CoarseGridIsLocatedByTheRationalFit) {
  const auto& p = preset("sample1").params;
  const auto points = model_points(p, kCase1AmplitudesM, 2, 50, 2);
  const auto rational = find_fixed_points(points);
  FixedPointOptions polynomial_only;
  polynomial_only.rational_fit = false;
  const auto polynomial = find_fixed_points(points, polynomial_only);
  const double fn = natural_frequency_hz(p);
  std::cout << "[ fixed points ] 2 Hz grid, noise-free: Q rational fit "
            << rational.Q.at(0).frequency_hz << " Hz, cubic " << polynomial.Q.at(0).frequency_hz
            << " Hz, fn " << fn << " Hz\n";
  EXPECT_NEAR(rational.Q.at(0).frequency_hz, fn, 0.02);
  EXPECT_GT(std::abs(polynomial.Q.at(0).frequency_hz - fn), 0.1);
}

// Rig data (time-domain model with its harmonics, 1 % noise, three seeds): Q within 0.1 Hz of
// fn for every pair of Case 1 amplitudes and for all four.
TEST(FixedPoints, RigDataPutQAtTheNaturalFrequency) {
  const auto& p = preset("sample1").params;
  const double fn = natural_frequency_hz(p);
  double worst = 0;
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    const auto points = rig_points(p, seed);
    const auto all = find_fixed_points(points);
    ASSERT_EQ(all.Q.size(), 1u) << all.message;
    EXPECT_EQ(all.Q[0].crossings, 6);
    EXPECT_NEAR(all.Q[0].frequency_hz, fn, 0.1);
    EXPECT_GT(all.Q[0].frequency_uncertainty_hz, 0);
    EXPECT_LT(all.Q[0].frequency_uncertainty_hz, 0.05);
    EXPECT_TRUE(test::contains(all.message, "points' k and k' uncertainties"));
    for (std::size_t i = 0; i < kCase1AmplitudesM.size(); ++i) {
      for (std::size_t j = i + 1; j < kCase1AmplitudesM.size(); ++j) {
        const auto pair =
            find_fixed_points(only_amplitudes(points, kCase1AmplitudesM[i], kCase1AmplitudesM[j]));
        ASSERT_EQ(pair.Q.size(), 1u) << pair.message;
        EXPECT_EQ(pair.Q[0].crossings, 1);
        EXPECT_NEAR(pair.Q[0].frequency_hz, fn, 0.1) << seed << " " << i << " " << j;
        worst = std::max(worst, std::abs(pair.Q[0].frequency_hz - fn));
      }
    }
  }
  std::cout << "[ fixed points ] rig Case 1, 1 % noise, 3 seeds x 6 pairs: max |fq - fn| = "
            << worst << " Hz\n";
}

// P: exact for br = 0 (within 0.2 Hz of the closed form on rig data); with the paper's br the
// model's P moves a little with the pair, and the data follow the model.
TEST(FixedPoints, RigDataPutPAtTheClosedForm) {
  const auto undamped = without_rubber_damping();
  const double fp = p_point(undamped).frequency_hz;
  double worst = 0;
  for (const std::uint64_t seed : {1u, 2u}) {
    const auto report = find_fixed_points(rig_points(undamped, seed));
    ASSERT_EQ(report.P.size(), 1u) << report.message;
    EXPECT_EQ(report.P[0].crossings, 6);
    for (const auto& c : report.P[0].members) {
      EXPECT_NEAR(c.frequency_hz, fp, 0.2);
      worst = std::max(worst, std::abs(c.frequency_hz - fp));
    }
    EXPECT_TRUE(test::near_rel(report.P[0].value, p_point(undamped).value, 0.02));
  }
  const auto& damped = preset("sample1").params;
  const auto measured = find_fixed_points(rig_points(damped, 1));
  const auto predicted = predicted_fixed_points(damped, kCase1AmplitudesM, 2, 50);
  ASSERT_EQ(predicted.P.size(), 1u);
  EXPECT_FALSE(predicted.P[0].closed_form);
  EXPECT_TRUE(test::contains(predicted.message, "P found numerically"));
  EXPECT_NEAR(measured.P.at(0).frequency_hz, predicted.P[0].frequency_hz, 0.2);
  std::cout << "[ fixed points ] P, br = 0: max |fp - closed form| = " << worst
            << " Hz over 2 seeds x 6 pairs; br = " << damped.br_ns_per_m << " N s/m: rig "
            << measured.P[0].frequency_hz << " Hz (spread " << measured.P[0].spread_hz
            << "), model " << predicted.P[0].frequency_hz << " Hz (spread "
            << predicted.P[0].spread_hz << "), closed form " << p_point(damped).frequency_hz
            << " Hz\n";
}

// R, S and T drift with the pair: their spreads in rig data are the model's, within 0.05 Hz.
TEST(FixedPoints, RigSpreadsOfRSTAreTheModels) {
  const auto& p = preset("sample1").params;
  const auto predicted = predicted_fixed_points(p, kCase1AmplitudesM, 2, 50);
  for (const std::uint64_t seed : {1u, 2u}) {
    const auto measured = find_fixed_points(rig_points(p, seed));
    for (const Property property :
         {Property::loss_angle, Property::quadrature, Property::damping}) {
      ASSERT_EQ(measured.of(property).size(), 2u) << measured.message;
      ASSERT_EQ(predicted.of(property).size(), 2u) << predicted.message;
      for (const auto& fp : measured.of(property)) {
        const auto& model = nearest(predicted.of(property), fp.frequency_hz);
        EXPECT_EQ(fp.crossings, 6);
        EXPECT_NEAR(fp.spread_hz, model.spread_hz, 0.05) << to_string(property);
        // The centre follows the model within the time domain's harmonics (<= 0.15 Hz here).
        EXPECT_NEAR(fp.frequency_hz, model.frequency_hz, 0.15) << to_string(property);
        if (seed == 1) {
          std::cout << "[ fixed points ] " << fixed_point_label(property) << " near "
                    << fp.frequency_hz << " Hz: rig spread " << fp.spread_hz << " Hz, model spread "
                    << model.spread_hz << " Hz (model centre " << model.frequency_hz << " Hz)\n";
        }
      }
    }
  }
}

// b = k' / w at one w: two k' curves cross exactly where the two b curves do, so T sits at S's
// frequencies (its value is S's divided by w). A check of the arithmetic, and a fact to know.
// (It holds exactly where both see the same windows: with stated uncertainties, sigma_b =
// sigma_k' / w; a pooled scatter can bracket the change of sign of b differently.)
TEST(FixedPoints, TIsAtTheFrequenciesOfS) {
  const auto report =
      find_fixed_points(model_points(preset("sample1").params, kCase1AmplitudesM, 2, 50, 2, 1e-4));
  ASSERT_EQ(report.S.size(), report.T.size());
  for (std::size_t i = 0; i < report.S.size(); ++i) {
    EXPECT_NEAR(report.T[i].frequency_hz, report.S[i].frequency_hz, 1e-9);
    ASSERT_EQ(report.T[i].members.size(), report.S[i].members.size());
    for (std::size_t m = 0; m < report.S[i].members.size(); ++m) {
      const auto& t = report.T[i].members[m];
      EXPECT_TRUE(test::near_rel(t.value * units::hz_to_rad_per_s(t.frequency_hz),
                                 report.S[i].members[m].value, 1e-9));
    }
  }
}

TEST(FixedPoints, PredictedQIsTheClosedFormForEveryPair) {
  const auto& p = preset("sample1").params;
  const auto predicted = predicted_fixed_points(p, kCase1AmplitudesM, 2, 50);
  ASSERT_EQ(predicted.Q.size(), 1u);
  EXPECT_TRUE(predicted.Q[0].closed_form);
  EXPECT_EQ(predicted.Q[0].crossings, 6);
  EXPECT_DOUBLE_EQ(predicted.Q[0].frequency_hz, q_point(p).frequency_hz);
  EXPECT_DOUBLE_EQ(predicted.Q[0].value, q_point(p).value);
  EXPECT_EQ(predicted.Q[0].spread_hz, 0);
  // The closed form agrees with the model's curves: k of two amplitudes is equal at fn.
  const EquivalentLinearModel model(p);
  const double fn = q_point(p).frequency_hz;
  EXPECT_TRUE(test::near_rel(model.stiffness(fn, mm_to_m(0.4)).real(),
                             model.stiffness(fn, mm_to_m(1.0)).real(), 1e-12));
  const auto undamped = predicted_fixed_points(without_rubber_damping(), kCase1AmplitudesM, 2, 50);
  EXPECT_TRUE(undamped.P.at(0).closed_form);
  EXPECT_TRUE(test::contains(undamped.message, "P from its closed form"));
  // Q outside the band: no Q, and the message says why.
  const auto high = predicted_fixed_points(p, kCase1AmplitudesM, 30, 50);
  EXPECT_TRUE(high.Q.empty());
  EXPECT_TRUE(test::contains(high.message, "outside the band"));
}

TEST(FixedPoints, OneAmplitudeGivesNoCrossingsAndSaysWhy) {
  const auto& p = preset("sample1").params;
  const auto points = model_points(p, std::vector{mm_to_m(0.4)}, 2, 50, 2);
  const auto report = find_fixed_points(points);
  EXPECT_TRUE(report.crossings.empty());
  for (const Property property : kProperties)
    EXPECT_TRUE(report.of(property).empty());
  ASSERT_EQ(report.amplitudes_m.size(), 1u);
  EXPECT_TRUE(test::contains(report.message, "one amplitude only"));
  EXPECT_TRUE(test::contains(find_fixed_points({}).message, "no points"));
  const auto predicted = predicted_fixed_points(p, std::vector{mm_to_m(0.4)}, 2, 50);
  EXPECT_TRUE(predicted.crossings.empty());
  EXPECT_TRUE(test::contains(predicted.message, "fewer than two"));
}

TEST(FixedPoints, NonFiniteInputIsInvalid) {
  auto points = model_points(preset("sample1").params, kCase1AmplitudesM, 2, 50, 2);
  auto bad = points;
  bad[7].stiffness_n_per_m = {std::numeric_limits<double>::quiet_NaN(), 1.0};
  EXPECT_TRUE(test::contains(test::invalid_input_message([&] { (void)find_fixed_points(bad); }),
                             "point 8"));
  bad = points;
  bad[3].frequency_hz = std::numeric_limits<double>::infinity();
  EXPECT_THROW((void)find_fixed_points(bad), InvalidInput);
  bad = points;
  bad[3].k_uncertainty_n_per_m = std::numeric_limits<double>::quiet_NaN();
  bad[3].k2_uncertainty_n_per_m = 1.0;
  EXPECT_THROW((void)find_fixed_points(bad), InvalidInput);
  bad = points;
  bad[0].amplitude_m = -1e-3;
  EXPECT_THROW((void)find_fixed_points(bad), InvalidInput);
  const auto& p = preset("sample1").params;
  EXPECT_THROW((void)predicted_fixed_points(p, kCase1AmplitudesM, 50, 2), InvalidInput);
  EXPECT_THROW((void)predicted_fixed_points(p, std::vector{mm_to_m(0.4), std::nan("")}, 2, 50),
               InvalidInput);
  FixedPointOptions options;
  options.cluster_gap_rel = 0;
  EXPECT_THROW((void)find_fixed_points(points, options), InvalidInput);
}

// Amplitudes that went through text and back differ in the last bits: still one curve each.
TEST(FixedPoints, NearlyEqualAmplitudesAreOneCurve) {
  auto points = model_points(preset("sample1").params, kCase1AmplitudesM, 2, 50, 2);
  for (std::size_t i = 0; i < points.size(); i += 2)
    points[i].amplitude_m *= 1 + 1e-12;
  const auto report = find_fixed_points(points);
  EXPECT_EQ(report.amplitudes_m.size(), 4u);
  ASSERT_EQ(report.Q.size(), 1u);
  EXPECT_EQ(report.Q[0].crossings, 6);
}

// Two curves that lie on top of each other within their noise are not crossings, however often
// their difference changes sign; nor are lone noisy points beyond 2 sigma.
TEST(FixedPoints, NoiseWigglesWhereCurvesCoincideAreNotCrossings) {
  const auto& p = preset("sample1").params;
  const auto curve = model_points(p, std::vector{mm_to_m(0.4)}, 2, 50, 2, 1e-3);
  std::vector<FrfPoint> points = curve;
  for (std::size_t i = 0; i < curve.size(); ++i) {
    FrfPoint twin = curve[i];
    twin.amplitude_m = mm_to_m(0.5);
    // Alternating offsets of 1.5 sigma of the difference, and one 3-sigma outlier.
    const double sigma = std::sqrt(2.0) * *curve[i].k_uncertainty_n_per_m;
    const double offset = (i % 2 == 0 ? 1.5 : -1.5) * sigma + (i == 9 ? 3 * sigma : 0.0);
    twin.stiffness_n_per_m += std::complex<double>(offset, -offset);
    points.push_back(twin);
  }
  const auto report = find_fixed_points(points);
  EXPECT_TRUE(report.crossings.empty()) << report.message;
  // Without the significance test every sign change would count.
  FixedPointOptions naive;
  naive.significance_sigma = 0;
  naive.min_points_per_side = 1;
  naive.max_frequency_uncertainty_per_step = 1e9;
  EXPECT_GT(find_fixed_points(points, naive).crossings.size(), 20u);
}

// Repeated dwells at one frequency are averaged into one point of the curve.
TEST(FixedPoints, RepeatedDwellsAreAveraged) {
  const auto& p = preset("sample1").params;
  auto points = model_points(p, kCase1AmplitudesM, 2, 50, 2);
  const auto once = find_fixed_points(points);
  const auto size = points.size();
  for (std::size_t i = 0; i < size; ++i)
    points.push_back(points[i]);
  const auto twice = find_fixed_points(points);
  ASSERT_EQ(twice.Q.size(), 1u);
  EXPECT_NEAR(twice.Q[0].frequency_hz, once.Q.at(0).frequency_hz, 1e-9);
}

}  // namespace
}  // namespace hem
