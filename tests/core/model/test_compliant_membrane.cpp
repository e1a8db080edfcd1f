// The compliant decoupler membrane (effects.hpp, docs/decoupler.md): off its cage it is linear,
// so every solver must give the closed form of its path, written here independently of hem's
// code; a very stiff compliance is the rigid membrane; its own coordinate reaches the time
// domain's shooting and the multi-harmonic balance.

#include <cmath>
#include <complex>

#include "hem/model/harmonic_balance.hpp"
#include "hem/model/multi_harmonic_balance.hpp"
#include "hem/model/presets.hpp"
#include "hem/model/time_domain.hpp"
#include "hem/support/units.hpp"
#include "hem_test.hpp"

namespace hem {
namespace {

using Complex = std::complex<double>;
using test::near_rel;

// The type 2 preset's membrane on sample 1 without the track's quadratic loss (Df 0): off the
// cage nothing in the model depends on the amplitude.
MountParams linear_type2() {
  MountParams p = preset("track-decoupler").params;
  p.Df = 0;
  return p;
}

// K* = kr + j w br + Ap^2 Ku / (1 + Ku/Zt + Ku/Zd): the chamber Ku loaded by the track and the
// decoupler in parallel, each as the pressure it needs per volume it passes,
//   Zt = rho li (-w^2 + j w 32 mu / (rho di^2)) / Ai,
//   Zd = -M1 w^2 + j w R1 + Kc Zm / (Kc + Zm),  Zm = Zs - Mm w^2 + j w Rm,
// M1 = rho ld / Ad, R1 = cf / Ad^2, Kc = 1 / (cb Ad^2), Zs = kd / Ad^2, Mm = mm / Ad^2,
// Rm = cm / Ad^2 (the lower chamber free, no mass at the top).
Complex closed_form(const MountParams& p, double f_hz) {
  const double w = 2 * units::kPi * f_hz;
  const Complex j(0, 1);
  const Decoupler& d = *p.effects.decoupler;
  const double A2 = d.Ad_m2 * d.Ad_m2;
  const Complex Zt = p.rho_kg_per_m3 * p.li_m *
                     (-w * w + j * w * 32.0 * p.mu_pa_s / (p.rho_kg_per_m3 * p.di_m * p.di_m)) /
                     p.Ai_m2;
  const double Kc = 1 / (d.cb_m_per_n * A2);
  const Complex Zm = d.kd_n_per_m / A2 - d.mm_kg / A2 * w * w + j * w * d.cm_ns_per_m / A2;
  const Complex Zd = -p.rho_kg_per_m3 * d.ld_m / d.Ad_m2 * w * w + j * w * d.cf_ns_per_m / A2 +
                     Kc * Zm / (Kc + Zm);
  const double Ku = p.Ku_n_per_m5;
  return p.kr_n_per_m + j * w * p.br_ns_per_m + p.Ap_m2 * p.Ap_m2 * Ku / (1.0 + Ku / Zt + Ku / Zd);
}

TEST(CompliantMembrane, EverySolverIsTheClosedFormOffTheCage) {
  const MountParams p = linear_type2();
  ASSERT_TRUE(p.effects.decoupler->compliant());
  const HarmonicBalanceModel balance(p);
  const MultiHarmonicBalanceModel multi(p);
  TimeDomainOptions tight;
  tight.min_steps_per_period = 512;
  tight.settle_tolerance_rel = 1e-11;
  double worst_balance = 0, worst_multi = 0, worst_time = 0;
  for (const double f : {20.0, 60.0, 100.0, 132.0, 150.0, 180.0, 200.0}) {
    SCOPED_TRACE(std::to_string(f) + " Hz");
    const Complex k = closed_form(p, f);
    const auto rel = [&](Complex model) { return std::abs(model - k) / std::abs(k); };
    worst_balance = std::max(worst_balance, rel(balance.stiffness(f, 0.05e-3)));
    worst_multi = std::max(worst_multi, rel(multi.stiffness(f, 0.1e-3)));
    const auto td = simulate_dwell(p, f, 0.1e-3, tight);
    EXPECT_TRUE(td.summary.converged) << td.summary.message;
    worst_time = std::max(worst_time, rel(td.stiffness_n_per_m));
  }
  std::printf(
      "compliant membrane against its closed form: one-harmonic %.1e, multi-harmonic "
      "%.1e, time domain %.1e\n",
      worst_balance, worst_multi, worst_time);
  EXPECT_LT(worst_balance, 1e-12);
  EXPECT_LT(worst_multi, 1e-9);
  EXPECT_LT(worst_time, 1e-6);
}

TEST(CompliantMembrane, AVeryStiffComplianceIsTheRigidMembrane) {
  // Rigid: fluid and membrane one body of mass rho ld Ad + mm and loss cf + cm.
  MountParams rigid = preset("track-decoupler").params;
  rigid.effects.decoupler->cb_m_per_n = 0;
  MountParams stiff = preset("track-decoupler").params;
  stiff.effects.decoupler->cb_m_per_n = 1e-11;  // kb 1e11 N/m: 1e7 times the chamber's Ku Ad^2
  const HarmonicBalanceModel a(rigid), b(stiff);
  for (const double f : {30.0, 130.0, 180.0})
    for (const double amplitude : {0.05e-3, 1e-3}) {
      EXPECT_TRUE(near_rel(a.stiffness(f, amplitude), b.stiffness(f, amplitude), 1e-6))
          << f << " Hz, " << amplitude << " m";
    }
  // The compliance is what moves the peak: the rigid membrane's differs by far.
  const HarmonicBalanceModel compliant(preset("track-decoupler").params);
  EXPECT_GT(std::abs(a.stiffness(180, 0.05e-3) - compliant.stiffness(180, 0.05e-3)),
            0.2 * std::abs(compliant.stiffness(180, 0.05e-3)));
}

TEST(CompliantMembrane, SeatedOnItsCageTheSolversStillAgree) {
  // At 1 mm near the track's resonance the membrane's surface is pressed into its cage: the
  // time domain's shooting and the multi-harmonic balance, both on its nine-state model,
  // agree; the one-harmonic balance within its describing-function error.
  const MountParams& p = preset("track-decoupler").params;
  const MultiHarmonicBalanceModel multi(p);
  const HarmonicBalanceModel balance(p);
  for (const double f : {9.0, 20.0, 48.0}) {
    SCOPED_TRACE(std::to_string(f) + " Hz");
    const auto td = simulate_dwell(p, f, 1e-3);
    ASSERT_TRUE(td.summary.converged) << td.summary.message;
    EXPECT_GT(td.total_harmonic_distortion, 1e-3);  // the cage is touched
    EXPECT_TRUE(near_rel(multi.stiffness(f, 1e-3), td.stiffness_n_per_m, 1e-4));
    EXPECT_TRUE(near_rel(balance.stiffness(f, 1e-3), td.stiffness_n_per_m, 0.15));
  }
}

}  // namespace
}  // namespace hem
