// Each effect (docs/effects.md) changes the dynamic stiffness the way the catalogue says, and where
// a closed form exists by that amount. Noise-free time-domain dwells of the sample-1 preset.

#include "hem/model/effects.hpp"

#include <functional>
#include <set>

#include "hem/model/equivalent_linear.hpp"
#include "hem/model/presets.hpp"
#include "hem/model/time_domain.hpp"
#include "hem/support/error.hpp"
#include "hem/support/units.hpp"
#include "hem_test.hpp"

namespace hem {
namespace {

using test::near_rel;
using units::hz_to_rad_per_s;
using units::mm_to_m;

MountParams base() {
  return preset("sample1").params;
}

std::complex<double> td(const MountParams& p, double f_hz, double a_mm) {
  const auto r = simulate_dwell(p, f_hz, mm_to_m(a_mm));
  EXPECT_TRUE(r.summary.converged) << r.summary.message;
  return r.stiffness_n_per_m;
}

// Frequency where the in-phase curves of two amplitudes cross (bisection on the time domain).
double q_crossing(const MountParams& p, double a_mm, double b_mm, double lo, double hi) {
  return test::bisect([&](double f) { return td(p, f, a_mm).real() - td(p, f, b_mm).real(); }, lo,
                      hi, 40);
}

TEST(Effects, DrivePointMassSubtractsMrOmegaSquared) {
  MountParams p = base();
  p.effects.drive_point_mass = DrivePointMass{0.05};
  for (double f : {50.0, 120.0, 200.0}) {
    const double w = hz_to_rad_per_s(f);
    const auto change = td(p, f, 0.05) - td(base(), f, 0.05);
    EXPECT_TRUE(near_rel(change.real(), -0.05 * w * w, 1e-3)) << f << " Hz";
    EXPECT_LT(std::abs(change.imag()), 1e-6 * std::abs(change.real()));
  }
}

TEST(Effects, ForceSensorLagRotatesKStarByOmegaTau) {
  MountParams p = base();
  const double tau = 150e-6;
  p.effects.force_sensor_lag = ForceSensorLag{tau};
  for (double f : {10.0, 60.0, 180.0}) {
    const auto lagged = td(p, f, 0.4);
    const auto clean = td(base(), f, 0.4);
    EXPECT_TRUE(near_rel(lagged, clean * std::polar(1.0, -hz_to_rad_per_s(f) * tau), 1e-9));
    // The loss angle is lower by 360 f tau degrees.
    EXPECT_NEAR(units::rad_to_deg(std::arg(clean) - std::arg(lagged)), 360 * f * tau, 1e-6);
  }
}

TEST(Effects, ForceSensorLagDelaysTheRecordedForce) {
  MountParams p = base();
  const double tau = 200e-6;
  p.effects.force_sensor_lag = ForceSensorLag{tau};
  TimeDomainOptions options;
  options.keep_signals = true;
  const double f = 40;
  const auto lagged = simulate_dwell(p, f, mm_to_m(0.4), options);
  const auto clean = simulate_dwell(base(), f, mm_to_m(0.4), options);
  // Sample k of the lagged force equals the clean force tau earlier; compare on the fundamental
  // by a single-bin DFT of the recorded samples.
  const auto fundamental = [](const std::vector<double>& x) {
    std::complex<double> sum = 0;
    for (std::size_t k = 0; k < x.size(); ++k) {
      sum += x[k] * std::polar(1.0, -2.0 * units::kPi * static_cast<double>(k) / 32.0);
    }
    return sum;
  };
  const auto ratio = fundamental(lagged.signals.force_n) / fundamental(clean.signals.force_n);
  EXPECT_NEAR(std::arg(ratio), -hz_to_rad_per_s(f) * tau, 1e-7);
  EXPECT_NEAR(std::abs(ratio), 1.0, 1e-7);
}

TEST(Effects, ChannelFilterOnEitherChannelScalesKStarByItsPole) {
  for (const double tau : {120e-6, -120e-6}) {
    MountParams p = base();
    p.effects.channel_filter = ChannelFilter{tau};
    TimeDomainOptions options;
    options.keep_signals = true;
    for (double f : {20.0, 150.0}) {
      const double w = hz_to_rad_per_s(f);
      const std::complex<double> pole(1, w * std::abs(tau));
      const auto filtered = simulate_dwell(p, f, mm_to_m(0.1), options);
      const auto clean = simulate_dwell(base(), f, mm_to_m(0.1), options);
      // tau > 0: the force reads F / (1 + j w tau); tau < 0: the displacement is filtered, which
      // the model carries as the force over the displacement, K* (1 + j w |tau|).
      const auto expected =
          tau > 0 ? clean.stiffness_n_per_m / pole : clean.stiffness_n_per_m * pole;
      EXPECT_TRUE(near_rel(filtered.stiffness_n_per_m, expected, 1e-9)) << tau << " s, " << f;
      EXPECT_TRUE(near_rel(
          EquivalentLinearModel(p).stiffness(f, mm_to_m(0.1)),
          EquivalentLinearModel(base()).stiffness(f, mm_to_m(0.1)) * (tau > 0 ? 1.0 / pole : pole),
          1e-12));
      // The recorded force went through the same response: its fundamental (a single-bin DFT
      // of the 32-point periods) over the clean one's.
      const auto fundamental = [](const std::vector<double>& x) {
        std::complex<double> sum = 0;
        for (std::size_t k = 0; k < x.size(); ++k)
          sum += x[k] * std::polar(1.0, -2.0 * units::kPi * static_cast<double>(k) / 32.0);
        return sum;
      };
      const auto ratio = fundamental(filtered.signals.force_n) / fundamental(clean.signals.force_n);
      EXPECT_TRUE(near_rel(ratio, tau > 0 ? 1.0 / pole : pole, 1e-7)) << tau << " s, " << f;
    }
  }
  Effects e;
  e.channel_filter = ChannelFilter{0.5};
  EXPECT_THROW(validate(e), InvalidInput);
}

TEST(Effects, LowerChamberComplianceRaisesFnBySqrtOnePlusKlOverKu) {
  MountParams p = base();
  const double ratio = 0.06;
  p.effects.lower_chamber_compliance = LowerChamberCompliance{ratio * p.Ku_n_per_m5};
  const double fn = natural_frequency_hz(base());
  const double expected = fn * std::sqrt(1 + ratio);
  EXPECT_TRUE(near_rel(natural_frequency_hz(p), expected, 1e-12));
  const double q = q_crossing(p, 0.4, 1.0, fn, fn * 1.1);
  EXPECT_NEAR(q, expected, 0.01);
  // Low band: k above kr by about Ap^2 Ku Kl / (Ku + Kl).
  const double A = p.Ap_m2 * p.Ap_m2 * p.Ku_n_per_m5;
  EXPECT_NEAR(td(p, 2, 0.4).real() - td(base(), 2, 0.4).real(), A * ratio / (1 + ratio),
              0.1 * A * ratio);
}

TEST(Effects, RubberViscoelasticityAddsTheMaxwellStiffness) {
  MountParams p = base();
  const MaxwellElement elements[] = {{0.15 * p.kr_n_per_m, 1 / (2 * units::kPi * 40)},
                                     {0.1 * p.kr_n_per_m, 1 / (2 * units::kPi * 120)}};
  p.effects.rubber_viscoelasticity = RubberViscoelasticity{{elements[0], elements[1]}};
  for (double f : {20.0, 60.0, 150.0}) {
    const double w = hz_to_rad_per_s(f);
    std::complex<double> maxwell = 0;
    for (const auto& e : elements) {
      const std::complex<double> jwt(0, w * e.tau_s);
      maxwell += e.k_n_per_m * jwt / (1.0 + jwt);
    }
    EXPECT_TRUE(near_rel(td(p, f, 0.05) - td(base(), f, 0.05), maxwell, 1e-7)) << f << " Hz";
    // The equivalent-linear model carries the same closed form.
    EXPECT_TRUE(
        near_rel(EquivalentLinearModel(p).stiffness(f, mm_to_m(0.05)), td(p, f, 0.05), 1e-3));
  }
  // In-phase stiffness keeps rising across the high band instead of a plateau.
  EXPECT_GT(td(p, 200, 0.05).real() - td(p, 100, 0.05).real(),
            td(base(), 200, 0.05).real() - td(base(), 100, 0.05).real() + 0.02 * p.kr_n_per_m);
}

TEST(Effects, ChamberWallDampingRaisesTheHighBandLossAngle) {
  MountParams p = base();
  const double eta = 0.1;  // w cu / Ku at 100 Hz
  p.effects.chamber_wall_damping = ChamberWallDamping{eta * p.Ku_n_per_m5 / hz_to_rad_per_s(100)};
  double previous_gap = 0;
  for (double f : {60.0, 120.0, 200.0}) {
    const double gap = units::rad_to_deg(std::arg(td(p, f, 0.05)) - std::arg(td(base(), f, 0.05)));
    EXPECT_GT(gap, 1.0) << f << " Hz";
    EXPECT_GT(gap, previous_gap) << "the extra loss angle grows with f";
    previous_gap = gap;
    EXPECT_TRUE(
        near_rel(EquivalentLinearModel(p).stiffness(f, mm_to_m(0.05)), td(p, f, 0.05), 1e-3));
  }
}

TEST(Effects, TurbulentTrackFlowLowersKPrimeAtResonanceMoreAtLargeAmplitude) {
  MountParams p = base();
  p.effects.turbulent_track_flow = TurbulentTrackFlow{1.0};
  const double fn = natural_frequency_hz(base());
  const double w = hz_to_rad_per_s(fn);
  const auto hydraulic_k2 = [&](const MountParams& m, double a) {
    return td(m, fn, a).imag() - w * m.br_ns_per_m;
  };
  const double at_04 = hydraulic_k2(p, 0.4) / hydraulic_k2(base(), 0.4);
  const double at_10 = hydraulic_k2(p, 1.0) / hydraulic_k2(base(), 1.0);
  EXPECT_LT(at_04, 1.0);
  EXPECT_LT(at_10, at_04 - 0.02) << "0.4 mm: " << at_04 << ", 1 mm: " << at_10;
  // Far from resonance at small amplitude the flow stays laminar: no change.
  EXPECT_TRUE(near_rel(td(p, 150, 0.05), td(base(), 150, 0.05), 1e-6));
}

TEST(Effects, EntrainedAirMovesTheFixedPointQWithAmplitude) {
  MountParams p = base();
  p.effects.entrained_air = EntrainedAir{3e-5};
  const double fn = natural_frequency_hz(base());
  const double q_small = q_crossing(p, 0.4, 0.6, fn * 0.85, fn * 1.05);
  const double q_large = q_crossing(p, 0.8, 1.0, fn * 0.85, fn * 1.05);
  EXPECT_GT(q_small - q_large, 0.2) << q_small << " vs " << q_large << " Hz";
  EXPECT_LT(q_small, fn);
  // Without air Q does not move (the paper's model).
  EXPECT_NEAR(q_crossing(base(), 0.4, 0.6, fn * 0.95, fn * 1.05),
              q_crossing(base(), 0.8, 1.0, fn * 0.95, fn * 1.05), 0.02);
  // Odd harmonics in the force.
  const auto r = simulate_dwell(p, 40, mm_to_m(1.0));
  EXPECT_GT(std::abs(r.force_harmonics[2]), 10 * std::abs(r.force_harmonics[1]));
}

TEST(Effects, EquivalentLinearRefusesNonlinearEffectsClearly) {
  MountParams p = base();
  p.effects.entrained_air = EntrainedAir{3e-5};
  try {
    EquivalentLinearModel model(p);
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("entrained_air"), std::string::npos) << e.what();
  }
}

TEST(Effects, ValidationNamesEffectAndField) {
  Effects e;
  e.force_sensor_lag = ForceSensorLag{-2e-2};
  try {
    validate(e);
    FAIL();
  } catch (const InvalidInput& error) {
    EXPECT_STREQ(error.what(),
                 "effect force_sensor_lag: tau_s must be within ±0.01 s (a channel's delay "
                 "against the other), got -0.02");
  }
  e.force_sensor_lag = ForceSensorLag{-1e-4};  // the displacement channel lags
  EXPECT_NO_THROW(validate(e));
  e = {};
  e.rubber_viscoelasticity = RubberViscoelasticity{};
  EXPECT_THROW(validate(e), InvalidInput);
  e = {};
  e.decoupler = Decoupler{.Ad_m2 = 1e-4,
                          .ld_m = 0.02,
                          .gap_m = 0,
                          .kd_n_per_m = 1e3,
                          .kc_n_per_m = 1e5,
                          .xi = 1,
                          .cb_m_per_n = 0,
                          .mm_kg = 0,
                          .cf_ns_per_m = 0,
                          .cm_ns_per_m = 0};
  EXPECT_THROW(validate(e), InvalidInput);
  // A compliant membrane needs its own mass; a negative loss is refused.
  e.decoupler->gap_m = 1e-3;
  EXPECT_NO_THROW(validate(e));
  e.decoupler->cb_m_per_n = 1e-4;
  EXPECT_THROW(validate(e), InvalidInput);
  e.decoupler->mm_kg = 0.02;
  EXPECT_NO_THROW(validate(e));
  e.decoupler->cm_ns_per_m = -1;
  EXPECT_THROW(validate(e), InvalidInput);
  e = {};
  e.entrained_air = EntrainedAir{std::nan("")};
  EXPECT_THROW(validate(e), InvalidInput);
  // Every term's id, each once (a count here would need editing with every new term).
  const std::set<std::string_view> ids(effect_ids().begin(), effect_ids().end());
  EXPECT_EQ(ids.size(), effect_ids().size());
  EXPECT_TRUE(ids.contains("force_sensor_lag"));
}

}  // namespace
}  // namespace hem
