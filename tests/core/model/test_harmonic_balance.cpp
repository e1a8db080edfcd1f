// The one-harmonic balance of the model with every effect: equal to the equivalent-linear model
// where that applies, and close to the time-domain model (the exact periodic response) where
// the effect is nonlinear, by no more than the describing function's own error.

#include "hem/model/harmonic_balance.hpp"

#include <cmath>

#include "hem/model/equivalent_linear.hpp"
#include "hem/model/presets.hpp"
#include "hem/model/time_domain.hpp"
#include "hem/support/error.hpp"
#include "hem/support/units.hpp"
#include "hem_test.hpp"

namespace hem {
namespace {

using units::mm_to_m;

using test::sample1;

double relative_difference(std::complex<double> a, std::complex<double> b) {
  return std::abs(a - b) / std::abs(b);
}

// Largest relative difference between the harmonic balance and the time domain over a grid
// around fn and in the high band, at the paper's amplitudes.
double worst_against_time_domain(const MountParams& p, std::initializer_list<double> amplitudes_mm,
                                 std::initializer_list<double> frequencies_hz) {
  const HarmonicBalanceModel model(p);
  double worst = 0;
  for (const double a : amplitudes_mm) {
    for (const double f : frequencies_hz) {
      const auto td = simulate_dwell(p, f, mm_to_m(a));
      EXPECT_TRUE(td.summary.converged) << f << " Hz " << a << " mm: " << td.summary.message;
      worst = std::max(worst,
                       relative_difference(model.stiffness(f, mm_to_m(a)), td.stiffness_n_per_m));
    }
  }
  return worst;
}

// The linear terms the equivalent-linear model writes in closed form, taken through the harmonic
// balance's own amplitude Newton instead: an entrained-air volume so large (1e6 m^3) that its
// softening is below 1e-15 forces that path without changing the physics. The two computations
// share no code past the parameters.
TEST(HarmonicBalance, GeneralBalanceOfTheLinearTermsEqualsTheEquivalentLinearClosedForm) {
  MountParams p = sample1();
  p.effects.rubber_viscoelasticity = RubberViscoelasticity{{{40e3, 1.0 / (2 * units::kPi * 60)}}};
  p.effects.chamber_wall_damping = ChamberWallDamping{2e5};
  p.effects.force_sensor_lag = ForceSensorLag{100e-6};
  p.effects.drive_point_mass = DrivePointMass{0.03};
  p.effects.lower_chamber_compliance = LowerChamberCompliance{0.05 * p.Ku_n_per_m5};
  const EquivalentLinearModel closed_form(p);
  MountParams forced = p;
  forced.effects.entrained_air = EntrainedAir{1e6};
  const HarmonicBalanceModel balance(forced);
  for (const double a : {0.1, 1.0}) {
    for (const double f : {4.0, 16.5, 40.0, 150.0}) {
      EXPECT_LT(relative_difference(balance.stiffness(f, mm_to_m(a)),
                                    closed_form.stiffness(f, mm_to_m(a))),
                1e-10)
          << f << " Hz " << a << " mm";
    }
  }
}

// Each linear term on its own against the time domain, with the track's quadratic loss removed
// (Df = 0) so that the whole model is linear and the one-harmonic balance is exact: what is
// left is the time domain's own error (RK4 on 256+ steps a period: 6e-8 measured).
class LinearTermAgainstTheTimeDomain
    : public ::testing::TestWithParam<std::pair<const char*, void (*)(MountParams&)>> {};

TEST_P(LinearTermAgainstTheTimeDomain, AgreesToTheIntegrationError) {
  MountParams p = sample1();
  p.Df = 0;
  GetParam().second(p);
  ASSERT_EQ(p.effects.active_ids().size(), 1u);
  const HarmonicBalanceModel model(p);
  MountParams without = p;
  without.effects = {};
  const HarmonicBalanceModel base(without);
  double worst = 0, effect_size = 0;
  for (const double f : {3.0, 16.0, 40.0, 150.0}) {
    const auto td = simulate_dwell(p, f, mm_to_m(0.5));
    ASSERT_TRUE(td.summary.converged) << f << " Hz: " << td.summary.message;
    const auto hb = model.stiffness(f, mm_to_m(0.5));
    worst = std::max(worst, relative_difference(hb, td.stiffness_n_per_m));
    effect_size = std::max(effect_size, relative_difference(hb, base.stiffness(f, 5e-4)));
  }
  std::printf("%s: harmonic balance vs time domain %.1e, the term itself moves K* by %.1f %%\n",
              GetParam().first, worst, 100 * effect_size);
  EXPECT_LT(worst, 1e-6);
  // The comparison means something only where the term changes K* far beyond that.
  EXPECT_GT(effect_size, 0.01);
}

INSTANTIATE_TEST_SUITE_P(
    EachLinearTerm, LinearTermAgainstTheTimeDomain,
    ::testing::Values(
        std::pair<const char*, void (*)(MountParams&)>{
            "rubber_viscoelasticity",
            [](MountParams& p) {
              p.effects.rubber_viscoelasticity =
                  RubberViscoelasticity{{{40e3, 1.0 / (2 * units::kPi * 60)}}};
            }},
        std::pair<const char*, void (*)(MountParams&)>{
            "chamber_wall_damping",
            [](MountParams& p) { p.effects.chamber_wall_damping = ChamberWallDamping{1e6}; }},
        std::pair<const char*, void (*)(MountParams&)>{
            "force_sensor_lag",
            [](MountParams& p) { p.effects.force_sensor_lag = ForceSensorLag{100e-6}; }},
        std::pair<const char*, void (*)(MountParams&)>{
            "drive_point_mass",
            [](MountParams& p) { p.effects.drive_point_mass = DrivePointMass{0.5}; }},
        std::pair<const char*, void (*)(MountParams&)>{"lower_chamber_compliance",
                                                       [](MountParams& p) {
                                                         p.effects.lower_chamber_compliance =
                                                             LowerChamberCompliance{0.05 *
                                                                                    p.Ku_n_per_m5};
                                                       }}),
    [](const auto& test_info) { return std::string(test_info.param.first); });

TEST(HarmonicBalance, BalanceOfTheBaseModelEqualsTheExactQuarticSolve) {
  // A turbulent law too weak to ever exceed the laminar one takes the nonlinear path but adds
  // nothing: the amplitude Newton must then reproduce the exact solve of Eq. (23).
  MountParams p = sample1();
  p.effects.turbulent_track_flow = TurbulentTrackFlow{1e-9};
  p.effects.lower_chamber_compliance = LowerChamberCompliance{0.05 * p.Ku_n_per_m5};
  p.effects.drive_point_mass = DrivePointMass{0.05};
  MountParams linear = p;
  linear.effects.turbulent_track_flow.reset();
  const HarmonicBalanceModel hb(p);
  const EquivalentLinearModel el(linear);
  for (const double a : {0.05, 0.4, 1.0}) {
    for (const double f : {4.0, 14.0, 16.5, 17.0, 30.0, 120.0}) {
      EXPECT_LT(relative_difference(hb.stiffness(f, mm_to_m(a)), el.stiffness(f, mm_to_m(a))),
                1e-11)
          << f << " Hz " << a << " mm";
    }
  }
}

TEST(HarmonicBalance, EntrainedAirGainIsTheFundamentalOfTheSofteningLaw) {
  EXPECT_DOUBLE_EQ(entrained_air_gain(0), 1.0);
  // Direct Fourier sum of x / (1 + |x|) for x = a cos t over 20000 samples.
  for (const double a : {0.01, 0.3, 2.0}) {
    double sum = 0;
    const int n = 20000;
    for (int i = 0; i < n; ++i) {
      const double c = std::cos(2 * units::kPi * (i + 0.5) / n);
      sum += a * c / (1 + a * std::abs(c)) * c;
    }
    EXPECT_NEAR(entrained_air_gain(a), 2 * sum / n / a, 1e-8) << a;
  }
  EXPECT_THROW(entrained_air_gain(-1), InvalidInput);
}

TEST(HarmonicBalance, TurbulentFlowWithinTheDescribingFunctionErrorOfTheTimeDomain) {
  MountParams p = sample1();
  p.effects.turbulent_track_flow = TurbulentTrackFlow{3.0};
  const double worst = worst_against_time_domain(p, {0.4, 1.0}, {10.0, 16.0, 18.0, 24.0, 40.0});
  std::printf("turbulent flow (scale 3): harmonic balance vs time domain, worst %.3f %%\n",
              100 * worst);
  // The paper's model alone differs by up to 2.2 % over Table 3 (test_time_domain).
  EXPECT_LT(worst, 0.03);
}

TEST(HarmonicBalance, EntrainedAirWithinTheDescribingFunctionErrorOfTheTimeDomain) {
  MountParams p = sample1();
  // 15 % softening at 1 mm: V0 about 6 x the piston volume swing.
  p.effects.entrained_air = EntrainedAir{6.0 * p.Ap_m2 * 1e-3};
  const double worst = worst_against_time_domain(p, {0.4, 1.0}, {10.0, 16.0, 18.0, 24.0, 40.0});
  std::printf("entrained air: harmonic balance vs time domain, worst %.3f %%\n", 100 * worst);
  EXPECT_LT(worst, 0.03);
  // The softening moves the in-phase crossing: Q is no longer fixed.
  const HarmonicBalanceModel model(p);
  const MountParams no_air = sample1();
  EXPECT_LT(model.stiffness(60, 1e-3).real(),
            EquivalentLinearModel(no_air).stiffness(60, 1e-3).real() * 0.97);
}

TEST(HarmonicBalance, DecouplerWithinTheDescribingFunctionErrorOfTheTimeDomain) {
  const MountParams p = preset("track-decoupler").params;
  const double small = worst_against_time_domain(p, {0.05, 0.1}, {60.0, 130.0, 180.0, 200.0});
  const double large = worst_against_time_domain(p, {0.4, 1.0}, {10.0, 16.0, 24.0, 40.0});
  std::printf(
      "decoupler: harmonic balance vs time domain, worst %.2f %% (small), %.2f %% (large)\n",
      100 * small, 100 * large);
  EXPECT_LT(small, 0.05);
  // At 1 mm the membrane strikes its cage near the track's resonance (the force's THD up to
  // 10 %): the describing function of the contact is off by up to a sixth there.
  EXPECT_LT(large, 0.20);
}

// A fit's next evaluation starts Newton from the previous amplitudes (model_fit.cpp): the same
// K* to Newton's tolerance in fewer steps, on the decoupler's contact and on Table 3.
TEST(HarmonicBalance, AStartAtNearbyParametersGivesTheSameAnswerInFewerSteps) {
  MountParams p = preset("track-decoupler").params;
  const HarmonicBalanceModel before(p);
  p.kr_n_per_m *= 1.001;
  p.effects.decoupler->gap_m *= 1.001;
  const HarmonicBalanceModel after(p);
  int cold_steps = 0, warm_steps = 0, points = 0;
  for (const double a : {0.05e-3, 0.1e-3, 0.4e-3, 1e-3}) {
    for (double f = 2; f <= 200; f *= 1.25) {
      const auto previous = before.solve(f, a);
      const auto cold = after.solve(f, a);
      const auto warm = after.solve(f, a, &previous.amplitudes);
      EXPECT_LT(std::abs(warm.stiffness_n_per_m - cold.stiffness_n_per_m),
                1e-10 * std::abs(cold.stiffness_n_per_m))
          << f << " Hz, " << a << " m";
      cold_steps += cold.iterations;
      warm_steps += warm.iterations;
      ++points;
    }
  }
  std::printf("Newton steps over %d points: %d from a start, %d afresh\n", points, warm_steps,
              cold_steps);
  EXPECT_LT(warm_steps, cold_steps / 2);
  // A start from which Newton cannot converge falls back to the fresh solve.
  const std::array<double, 3> nonsense{1e3, 1e3, 0};
  EXPECT_LT(
      std::abs(after.stiffness(14, 0.8e-3) - after.solve(14, 0.8e-3, &nonsense).stiffness_n_per_m),
      1e-10 * std::abs(after.stiffness(14, 0.8e-3)));
}

TEST(HarmonicBalance, RejectsBadPoints) {
  const HarmonicBalanceModel model(sample1());
  EXPECT_THROW(model.stiffness(0, 1e-3), InvalidInput);
  EXPECT_THROW(model.stiffness(10, -1e-3), InvalidInput);
  EXPECT_THROW(model.stiffness(std::nan(""), 1e-3), InvalidInput);
}

}  // namespace
}  // namespace hem
