#pragma once
// The fluid side of the time-domain model (time_domain.hpp) at one instant, for any solver of
// it (internal to hem_core): the chamber pressures, the accelerations of the track's and the
// decoupler's fluid, from the fluid state and the drive. The time-domain shooting integrates
// these; the multi-harmonic balance evaluates them on its time grid. One definition, so that
// both solve exactly the same equations.

#include <algorithm>
#include <cmath>
#include <utility>

#include "hem/model/model_term.hpp"
#include "hem/model/params.hpp"
#include "hem/support/units.hpp"

namespace hem::detail {

// y2, y2' (track), xd, xd' (decoupler fluid; 0 without a decoupler) and xm, xm' (a compliant
// membrane's own displacement; 0 for a rigid one, which moves with xd).
struct FluidState {
  double y2 = 0, y2_rate = 0, xd = 0, xd_rate = 0, xm = 0, xm_rate = 0;
};

// The second derivatives of the coordinates of FluidState.
struct FluidAccelerations {
  double track = 0, decoupler = 0, membrane = 0;
};

// The decoupler's free oscillations against the chambers (the track blocked), squared, (rad/s)²:
// `fluid` of the holes' fluid (with a rigid membrane, of the two as one) inside the gap, `contact`
// the fastest with the membrane on its cage (kc added).
struct DecouplerOscillations {
  double fluid = 0, contact = 0;
};
inline DecouplerOscillations decoupler_oscillations(const MountParams& p,
                                                    const TermContributions& terms) {
  const auto& d = terms.decoupler;
  if (!d) return {};
  const double Kl = p.Kl_n_per_m5 + terms.lower_compliance_n_per_m5;
  const double chamber = (p.Ku_n_per_m5 + Kl) * d->Ad_m2 * d->Ad_m2;
  const double fluid_mass = p.rho_kg_per_m3 * d->ld_m * d->Ad_m2;
  if (!d->compliant()) {
    const double mass = fluid_mass + d->mm_kg;
    return {(chamber + d->kd_n_per_m) / mass, (chamber + d->kd_n_per_m + d->kc_n_per_m) / mass};
  }
  // Each body on the springs it touches (the cage on the holes' fluid, which the membrane's
  // surface moves with): a bound of the coupled pair's faster mode.
  const double kb = 1.0 / d->cb_m_per_n;
  const double fluid = (chamber + kb) / fluid_mass;
  const double membrane = (kb + d->kd_n_per_m) / d->mm_kg;
  return {fluid, std::max(fluid + d->kc_n_per_m / fluid_mass, membrane)};
}

// The decoupler's fastest free oscillation (the membrane on its cage), in Hz: the model's
// fastest motion when the decoupler is present (0 without one).
inline double contact_frequency_hz(const MountParams& p) {
  return std::sqrt(decoupler_oscillations(p, contributions(p.effects)).contact) /
         (2.0 * units::kPi);
}

class MountDynamics {
 public:
  // `contact_smoothing`: TimeDomainOptions::decoupler_contact_smoothing (a fraction of the gap).
  MountDynamics(const MountParams& p, double contact_smoothing)
      : p_(p),
        terms_(contributions(p.effects)),
        Kl_(p.Kl_n_per_m5 + terms_.lower_compliance_n_per_m5),
        mass_(p.mr_kg + terms_.mass_kg),
        laminar_(32.0 * p.mu_pa_s / (p.rho_kg_per_m3 * p.di_m * p.di_m)),
        local_(p.Df * p.xi_d / (2.0 * p.li_m)),
        contact_width_(terms_.decoupler ? contact_smoothing * terms_.decoupler->gap_m : 0.0) {}

  // Where the terms enter (model_term.hpp).
  const TermContributions& terms() const { return terms_; }

  // The mass at the top: the paper's mr and the drive_point_mass effect.
  double mass() const { return mass_; }

  // p1 from the upper chamber's volume change V = Ai y2 + Ad xd - Ap y1 (and its rate), p2 from
  // the lower chamber's.
  std::pair<double, double> pressures(const FluidState& x, double y1, double y1_rate) const {
    const double Ad = terms_.decoupler ? terms_.decoupler->Ad_m2 : 0.0;
    const double fluid = p_.Ai_m2 * x.y2 + Ad * x.xd;
    const double volume = fluid - p_.Ap_m2 * y1;
    double p1 = p_.Ku_n_per_m5 * volume;
    if (terms_.air_volume_m3) p1 /= 1.0 + std::abs(volume) / *terms_.air_volume_m3;
    if (const double cu = terms_.wall_damping_pa_s_per_m3; cu != 0) {
      const double rate = p_.Ai_m2 * x.y2_rate + Ad * x.xd_rate - p_.Ap_m2 * y1_rate;
      p1 += cu * rate;
    }
    return {p1, -Kl_ * fluid};
  }

  // y2'' (Eq. 16 with the chambers' pressures), xd'' and xm'' (0 without a decoupler; xm'' 0
  // for a rigid membrane).
  FluidAccelerations accelerations(const FluidState& x, double y1, double y1_rate) const {
    const auto [p1, p2] = pressures(x, y1, y1_rate);
    const double dp = p2 - p1;  // drives the fluid from the lower to the upper chamber
    FluidAccelerations a;
    a.track = dp / (p_.rho_kg_per_m3 * p_.li_m) - track_friction(x.y2_rate) -
              local_ * std::abs(x.y2_rate) * x.y2_rate;
    if (const auto& d = terms_.decoupler) {
      // Per unit of the fluid's area: rho ld xd'' = dp - (link force) / Ad - rho xi |u| u / 2.
      const double u = x.xd_rate;
      const double quadratic = 0.5 * p_.rho_kg_per_m3 * d->xi * std::abs(u) * u;
      if (!d->compliant()) {
        // Fluid and membrane as one body (mm, cf, cm 0: the form of before, to the last bit).
        const double link = membrane_force(x.xd) + (d->cf_ns_per_m + d->cm_ns_per_m) * u;
        a.decoupler =
            (dp - link / d->Ad_m2 - quadratic) / (p_.rho_kg_per_m3 * d->ld_m + d->mm_kg / d->Ad_m2);
      } else {
        // The cage stops the membrane's surface, whose swept volume is the holes' flow Ad xd.
        const double bulge = (x.xd - x.xm) / d->cb_m_per_n;  // the compliance's force
        a.decoupler =
            (dp - (bulge + d->cf_ns_per_m * u + contact_force(x.xd)) / d->Ad_m2 - quadratic) /
            (p_.rho_kg_per_m3 * d->ld_m);
        a.membrane = (bulge - d->kd_n_per_m * x.xm - d->cm_ns_per_m * x.xm_rate) / d->mm_kg;
      }
    }
    return a;
  }

 private:
  // Friction in the track as an acceleration: laminar C v (Eq. 16), or with the
  // turbulent_track_flow effect the Darcy factor max(64/Re, s 0.3164 Re^-1/4).
  double track_friction(double v) const {
    const double laminar = laminar_ * v;
    const auto& turbulent = terms_.turbulent_scale;
    if (!turbulent || v == 0) return laminar;
    const double reynolds = p_.rho_kg_per_m3 * std::abs(v) * p_.di_m / std::max(p_.mu_pa_s, 1e-300);
    const double blasius =
        *turbulent * 0.3164 / std::pow(reynolds, 0.25) * std::abs(v) * v / (2.0 * p_.di_m);
    return std::abs(blasius) > std::abs(laminar) ? blasius : laminar;
  }

  // On the membrane's surface displacement x (xd): kd x inside the gap, plus the cage's
  // kc (|x| - h) sign(x) beyond it (contact_force). With a smoothing width w the
  // contact term is kc w (t^3 - t^4 / 2), t = (|x| - h) / w, over 0 < t < 1: the force starts
  // where the membrane touches the cage (not before), its slope rises as smoothstep(t) from 0 to
  // kc, and it joins kc (|x| - h - w/2) with equal value, slope and curvature (C2): once
  // seated, the sharp law with the gap lengthened by w/2.
  double membrane_force(double x) const {
    return terms_.decoupler->kd_n_per_m * x + contact_force(x);
  }
  double contact_force(double x) const {
    const auto& d = *terms_.decoupler;
    const double beyond = std::abs(x) - d.gap_m;
    if (beyond <= 0) return 0;
    double seated = beyond - 0.5 * contact_width_;
    if (beyond < contact_width_) {
      const double t = beyond / contact_width_;
      seated = contact_width_ * t * t * t * (1.0 - 0.5 * t);
    }
    return std::copysign(d.kc_n_per_m * seated, x);
  }

  const MountParams& p_;
  TermContributions terms_;
  double Kl_, mass_, laminar_, local_, contact_width_;
};

}  // namespace hem::detail
