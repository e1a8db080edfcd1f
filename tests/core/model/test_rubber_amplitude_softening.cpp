// The nuisance rubber_amplitude_softening (core/src/effects/rubber_amplitude_softening.cpp),
// added through the registry alone: every solver takes it from its contribution. Its law is
// Kraus' with exponent 1/2: kr (1 - s g), br (1 + d g), g = Y1 / (Y1 + Yc).

#include <cmath>
#include <complex>
#include <string>

#include "hem/diagnosis/effect_candidates.hpp"
#include "hem/identification/model_fit.hpp"
#include "hem/model/equivalent_linear.hpp"
#include "hem/model/harmonic_balance.hpp"
#include "hem/model/model_term.hpp"
#include "hem/model/multi_harmonic_balance.hpp"
#include "hem/model/presets.hpp"
#include "hem/model/time_domain.hpp"
#include "hem/support/error.hpp"
#include "hem/support/units.hpp"
#include "hem_test.hpp"

namespace hem {
namespace {

constexpr double kSoftening = 0.06, kDampingRise = 0.08, kCorner = 0.3e-3;

MountParams softening_sample1() {
  MountParams p = preset("inertia-track-216").params;
  p.effects.rubber_amplitude_softening =
      RubberAmplitudeSoftening{kSoftening, kDampingRise, kCorner};
  return p;
}

double g(double amplitude_m) {
  return amplitude_m / (amplitude_m + kCorner);
}

TEST(RubberAmplitudeSoftening, IsANuisanceOfTheRubberNeverACandidateCause) {
  const auto& term = model_term("rubber_amplitude_softening");
  EXPECT_EQ(term.kind(), EffectKind::nuisance);
  // The diagnosis fits it on the baseline (nuisance_candidates), never as a cause.
  ASSERT_NE(term.candidate(), nullptr);
  EXPECT_THROW((void)effect_candidate("rubber_amplitude_softening"), InvalidInput);
  EXPECT_TRUE(term.acts_on_rubber_part());
  // It stays on the main-rubber-only mount, and it is not the paper's model.
  EXPECT_TRUE(rubber_only(softening_sample1()).effects.rubber_amplitude_softening.has_value());
  EXPECT_FALSE(contributions(softening_sample1().effects).only_paper_parameters());
  EXPECT_FALSE(softening_sample1().effects.has_nonlinear());
}

// On the main-rubber-only mount K* is the rubber's alone: k = kr (1 - s g), k' = w br (1 + d g).
TEST(RubberAmplitudeSoftening, TheRubberPartFollowsKrausLaw) {
  const MountParams rubber = rubber_only(softening_sample1());
  const HarmonicBalanceModel model(rubber);
  const double w = units::hz_to_rad_per_s(20);
  for (const double amplitude : {0.05e-3, 0.3e-3, 1e-3}) {
    const auto k = model.stiffness(20, amplitude);
    EXPECT_NEAR(k.real(), rubber.kr_n_per_m * (1 - kSoftening * g(amplitude)),
                1e-9 * rubber.kr_n_per_m)
        << amplitude;
    EXPECT_NEAR(k.imag(), w * rubber.br_ns_per_m * (1 + kDampingRise * g(amplitude)),
                1e-9 * rubber.kr_n_per_m)
        << amplitude;
  }
  // 0.05 to 1 mm: k falls by 1 - (1 - s g(1 mm)) / (1 - s g(0.05 mm)), 3.8 % here.
  const double fall = 1 - model.stiffness(20, 1e-3).real() / model.stiffness(20, 0.05e-3).real();
  EXPECT_NEAR(fall, 0.0379, 0.0002);
}

// The mount at a dwell is the paper's model with kr and br at that amplitude, in the closed
// forms, the harmonic balance and the time domain alike.
TEST(RubberAmplitudeSoftening, EverySolverIsThePapersModelWithTheDwellsRubber) {
  const MountParams softening = softening_sample1();
  const EquivalentLinearModel closed(softening);
  const HarmonicBalanceModel balance(softening);
  const MultiHarmonicBalanceModel multi(softening);
  for (const double f : {4.0, 11.0, 60.0}) {
    for (const double amplitude : {0.1e-3, 1e-3}) {
      SCOPED_TRACE(std::to_string(f) + " Hz, " + std::to_string(amplitude) + " m");
      MountParams dwell = preset("inertia-track-216").params;
      dwell.kr_n_per_m *= 1 - kSoftening * g(amplitude);
      dwell.br_ns_per_m *= 1 + kDampingRise * g(amplitude);
      const auto expected = EquivalentLinearModel(dwell).stiffness(f, amplitude);
      const auto rel = [&](std::complex<double> k) { return std::abs(k / expected - 1.0); };
      EXPECT_LT(rel(closed.stiffness(f, amplitude)), 1e-12);
      EXPECT_LT(rel(balance.stiffness(f, amplitude)), 1e-12);
      // The periodic solvers carry the track's quadratic loss beyond one harmonic: the same
      // model's own time domain and multi-harmonic balance are the reference for them.
      const auto td = simulate_dwell(softening, f, amplitude).stiffness_n_per_m;
      const auto td_dwell = simulate_dwell(dwell, f, amplitude).stiffness_n_per_m;
      EXPECT_LT(std::abs(td / td_dwell - 1.0), 1e-8);
      const auto mhb = multi.solve(f, amplitude).stiffness_n_per_m;
      EXPECT_LT(std::abs(mhb / td - 1.0), 1e-5);
      // And the nuisance does move K*: by more than 0.5 % at 1 mm.
      if (amplitude == 1e-3) {
        const auto paper = EquivalentLinearModel(preset("inertia-track-216").params);
        EXPECT_GT(std::abs(closed.stiffness(f, amplitude) / paper.stiffness(f, amplitude) - 1.0),
                  0.005);
      }
    }
  }
}

TEST(RubberAmplitudeSoftening, BadValuesAreRefusedByName) {
  MountParams p = softening_sample1();
  p.effects.rubber_amplitude_softening->softening = 1.2;
  try {
    validate(p);
    FAIL() << "a softening of 120 % was taken";
  } catch (const InvalidInput& e) {
    EXPECT_TRUE(test::contains(e.what(), "rubber_amplitude_softening: softening must be in [0, 1)"))
        << e.what();
  }
  p = softening_sample1();
  p.effects.rubber_amplitude_softening->corner_m = 0;
  EXPECT_THROW(validate(p), InvalidInput);
  p.effects.rubber_amplitude_softening->corner_m = std::nan("");
  EXPECT_THROW(validate(p), InvalidInput);
}

}  // namespace
}  // namespace hem
