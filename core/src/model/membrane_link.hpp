#pragma once
// The decoupler's membrane in the frequency domain (internal to hem_core), for the one-harmonic
// balance (harmonic_balance.cpp) and the time domain's start from it (time_domain.cpp): the force
// per displacement of the holes' fluid xd the membrane answers with, its cage's contact by its
// describing function, and how a compliant membrane's rigid motion follows xd (effects.hpp).
// One definition, so that the start is the balance's.

#include <cmath>
#include <complex>

#include "hem/model/effects.hpp"
#include "hem/support/units.hpp"

namespace hem::detail {

// Describing function of the dead-zone contact spring kc (|x| - h) beyond the half-gap h, at the
// amplitude X of xd.
inline double contact_gain(const Decoupler& d, double X) {
  if (X <= d.gap_m) return 0;
  const double r = d.gap_m / X;
  return d.kc_n_per_m * (1.0 - 2.0 / units::kPi * (std::asin(r) + r * std::sqrt(1.0 - r * r)));
}

struct MembraneLink {
  std::complex<double> force_per_m;    // on xd, N/m (complex: the losses at w)
  std::complex<double> follows = 1.0;  // Xm / Xd: 1 for a rigid membrane
};

// At w (rad/s) and the amplitude X of xd. Rigid: the membrane moves with the fluid,
// kd + contact - mm w^2 + j w (cf + cm). Compliant: the cage and cf act on xd, and the compliance
// kb = 1 / cb in series with the membrane's rigid motion (own = kd - mm w^2 + j w cm), which
// follows as Xm = kb Xd / (kb + own).
inline MembraneLink membrane_link(const Decoupler& d, double w, double X) {
  const std::complex<double> own(d.kd_n_per_m - d.mm_kg * w * w, w * d.cm_ns_per_m);
  const std::complex<double> cage(contact_gain(d, X), w * d.cf_ns_per_m);
  if (!d.compliant()) return {own + cage};
  const double kb = 1.0 / d.cb_m_per_n;
  const std::complex<double> follows = kb / (kb + own);
  return {cage + own * follows, follows};
}

}  // namespace hem::detail
