#include "hem/model/equivalent_linear.hpp"

#include <cmath>
#include <functional>
#include <iostream>

#include "hem/measurement/dynamic_properties.hpp"
#include "hem/model/presets.hpp"
#include "hem/support/error.hpp"
#include "hem/support/units.hpp"
#include "hem_test.hpp"

namespace hem {
namespace {

using test::near_rel;
using units::mm_to_m;

using test::sample1;

double crossing(const std::function<double(double)>& g, double lo, double hi) {
  return test::bisect(g, lo, hi);
}

TEST(EquivalentLinear, MatchesTheIndependentReferenceEverywhere) {
  const auto reference = test::read_reference_csv("reference-eqlin-sample1.csv");
  // The reference's parameters are the sample-1 preset.
  EXPECT_DOUBLE_EQ(reference.params["Ku_n_per_m5"].get<double>(), sample1().Ku_n_per_m5);
  EXPECT_DOUBLE_EQ(reference.params["Df"].get<double>(), sample1().Df);
  ASSERT_EQ(reference.rows.size(), 600u);
  const EquivalentLinearModel model(sample1());
  double worst = 0;
  for (const auto& row : reference.rows) {
    const std::complex<double> expected(row.at("k_n_per_mm"), row.at("k2_n_per_mm"));
    const auto k = model.stiffness(row.at("frequency_hz"), mm_to_m(row.at("amplitude_mm"))) * 1e-3;
    worst = std::max(worst, std::abs(k - expected) / std::abs(expected));
  }
  std::cout << "[ reference ] largest relative difference of K* over 600 points: " << worst << "\n";
  EXPECT_LT(worst, 1e-9);
}

TEST(EquivalentLinear, AmplitudeEquationHoldsToMachinePrecision) {
  const EquivalentLinearModel model(sample1());
  const auto& c = model.coefficients();
  int most_iterations = 0;
  for (double a_mm : {0.01, 0.05, 0.1, 0.4, 1.0, 3.0}) {
    for (double f = 1; f <= 400; f *= 1.07) {
      const double a = mm_to_m(a_mm);
      const auto solution = model.solve_fluid_amplitude(f, a);
      const double y2 = solution.fluid_amplitude_m;
      // Y2 = |Hf(Y2)| Y1, the fixed point of Eq. (23).
      EXPECT_TRUE(near_rel(std::abs(model.fluid_transfer(f, y2)) * a, y2, 4e-15)) << f << " Hz";
      most_iterations = std::max(most_iterations, solution.newton_iterations);
      ASSERT_GT(c.E, 0);
    }
  }
  EXPECT_LE(most_iterations, 8);
}

TEST(EquivalentLinear, ExactSolveEqualsClosedFormAtResonance) {
  const auto& p = sample1();
  const EquivalentLinearModel model(p);
  const double fn = natural_frequency_hz(p);
  for (double a_mm : {0.05, 0.1, 0.4, 0.6, 0.8, 1.0}) {
    const double a = mm_to_m(a_mm);
    EXPECT_TRUE(near_rel(model.solve_fluid_amplitude(fn, a).fluid_amplitude_m,
                         fluid_amplitude_at_resonance(p, a), 1e-12));  // Eq. (37)
    const auto k = model.stiffness(fn, a);
    const auto closed = stiffness_at_resonance(p, a);  // Eqs. (38)-(44)
    EXPECT_TRUE(near_rel(k.real(), closed.real(), 1e-12));
    EXPECT_TRUE(near_rel(k.imag(), closed.imag(), 1e-12));
  }
}

TEST(EquivalentLinear, FixedPointQIsAtFnForEveryAmplitude) {
  const auto& p = sample1();
  const EquivalentLinearModel model(p);
  const auto q = q_point(p);
  EXPECT_NEAR(q.frequency_hz, 16.5, 0.05);
  const double amplitudes[] = {0.05, 0.1, 0.4, 0.6, 0.8, 1.0};
  for (const double a : amplitudes) {
    EXPECT_TRUE(near_rel(model.stiffness(q.frequency_hz, mm_to_m(a)).real(), q.value, 1e-12));
  }
  // Found as a crossing of the measured-style curves, pair by pair, without the closed form.
  for (std::size_t i = 0; i + 1 < std::size(amplitudes); ++i) {
    const double f = crossing(
        [&](double x) {
          return model.stiffness(x, mm_to_m(amplitudes[i])).real() -
                 model.stiffness(x, mm_to_m(amplitudes[i + 1])).real();
        },
        15.5, 17.5);
    EXPECT_NEAR(f, 16.5, 0.05);
    EXPECT_TRUE(near_rel(f, q.frequency_hz, 1e-9));
  }
}

TEST(EquivalentLinear, FixedPointPOfTheUndampedRubberModelIsTheClosedForm) {
  MountParams p = sample1();
  p.br_ns_per_m = 0;
  const EquivalentLinearModel model(p);
  const auto closed = p_point(p);
  EXPECT_NEAR(closed.frequency_hz, 13.8, 0.1);  // docs/model.md
  const double pairs[][2] = {{0.05, 0.1}, {0.4, 1.0}, {0.1, 0.8}};
  for (const auto& pair : pairs) {
    const double f = crossing(
        [&](double x) {
          return std::abs(model.stiffness(x, mm_to_m(pair[0]))) -
                 std::abs(model.stiffness(x, mm_to_m(pair[1])));
        },
        12.5, 15.0);
    EXPECT_TRUE(near_rel(f, closed.frequency_hz, 1e-9)) << pair[0] << "/" << pair[1] << " mm";
    EXPECT_TRUE(near_rel(std::abs(model.stiffness(closed.frequency_hz, mm_to_m(pair[0]))),
                         closed.value, 1e-9));
  }
  EXPECT_DOUBLE_EQ(closed.value, q_point(p).value);  // K at P equals k at Q (docs/model.md)
}

TEST(EquivalentLinear, LowAndHighBandLimits) {
  MountParams p = sample1();
  p.Kl_n_per_m5 = 0.05 * p.Ku_n_per_m5;
  const EquivalentLinearModel model(p);
  EXPECT_TRUE(near_rel(model.stiffness(1e-3, mm_to_m(0.4)).real(),
                       low_band_inphase_limit_n_per_m(p), 1e-6));
  EXPECT_TRUE(near_rel(model.stiffness(1e5, mm_to_m(0.4)).real(),
                       high_band_inphase_limit_n_per_m(p), 1e-6));
  EXPECT_TRUE(near_rel(model.stiffness(1e5, mm_to_m(0.4)).imag(),
                       units::hz_to_rad_per_s(1e5) * p.br_ns_per_m, 1e-3));
}

TEST(EquivalentLinear, BandMeanMatchesTheReference) {
  const auto reference = test::read_reference_csv("reference-eqlin-sample1.csv");
  double sum = 0;
  int n = 0;
  for (const auto& row : reference.rows) {
    if (row.at("amplitude_mm") == 0.05 && row.at("frequency_hz") >= 50) {
      sum += row.at("k_n_per_mm");
      ++n;
    }
  }
  ASSERT_EQ(n, 76);
  const EquivalentLinearModel model(sample1());
  EXPECT_TRUE(near_rel(mean_inphase_stiffness_n_per_m(model, mm_to_m(0.05), 50, 200, 2) * 1e-3,
                       sum / n, 1e-9));
}

TEST(EquivalentLinear, DynamicPropertiesFollowEquationOne) {
  const EquivalentLinearModel model(sample1());
  const double f = 12.0;
  const auto k = model.stiffness(f, mm_to_m(0.05));
  const auto props = dynamic_properties(k, f);
  EXPECT_LT(props.inphase_n_per_m, 0);  // below Q at small amplitude k turns negative...
  EXPECT_GT(units::rad_to_deg(props.loss_angle_rad), 90.0);  // ...so phi exceeds 90 degrees
  EXPECT_DOUBLE_EQ(props.modulus_n_per_m, std::abs(k));
  EXPECT_DOUBLE_EQ(props.damping_ns_per_m, k.imag() / units::hz_to_rad_per_s(f));
  EXPECT_NEAR(std::tan(props.loss_angle_rad), k.imag() / k.real(), 1e-12);
}

TEST(EquivalentLinear, RubberOnlyMountIsKrPlusJOmegaBr) {
  const auto& p = preset("rubber").params;
  const EquivalentLinearModel model(p);
  const auto k = model.stiffness(30, mm_to_m(0.4));
  EXPECT_DOUBLE_EQ(k.real(), p.kr_n_per_m);
  EXPECT_DOUBLE_EQ(k.imag(), units::hz_to_rad_per_s(30) * p.br_ns_per_m);
}

TEST(EquivalentLinear, RejectsBadPoints) {
  const EquivalentLinearModel model(sample1());
  EXPECT_THROW((void)model.stiffness(0, 1e-3), InvalidInput);
  EXPECT_THROW((void)model.stiffness(-5, 1e-3), InvalidInput);
  EXPECT_THROW((void)model.stiffness(10, -1e-3), InvalidInput);
  EXPECT_THROW((void)model.stiffness(10, std::nan("")), InvalidInput);
  MountParams bad = sample1();
  bad.Ai_m2 = -1;
  EXPECT_THROW(EquivalentLinearModel{bad}, InvalidInput);
}

TEST(EquivalentLinear, ParametersWhoseCoefficientsOverflowAreRefused) {
  // Every value is finite and in range, yet a coefficient of Eqs. (18)-(23) is not. Unchecked,
  // rho = 1e-310 and Ap = 1e300 threw a misleading NumericalFailure "no damping and excitation
  // at resonance"; di = 1e-160 gave a K* computed through inf.
  const auto message = [](const char* key, double value) {
    MountParams p = sample1();
    if (std::string_view(key) == "rho") p.rho_kg_per_m3 = value;
    if (std::string_view(key) == "di") p.di_m = value;
    if (std::string_view(key) == "Ap") p.Ap_m2 = value;
    return test::invalid_input_message([&] { (void)EquivalentLinearModel(p); });
  };
  EXPECT_EQ(message("rho", 1e-310),
            "the parameters are outside the range the model can compute: wn = sqrt(Ai (Ku + Kl) / "
            "(rho li)) is inf");
  EXPECT_EQ(message("di", 1e-160),
            "the parameters are outside the range the model can compute: C = 32 mu / (rho di^2) is "
            "inf");
  EXPECT_EQ(message("Ap", 1e300),
            "the parameters are outside the range the model can compute: E = Ap Ku / (Ai (Ku + "
            "Kl)) is inf");
}

}  // namespace
}  // namespace hem
