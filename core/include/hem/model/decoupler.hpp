#pragma once
// The decoupler membrane's fluid resonance (core/src/effects/decoupler.cpp), for the effect's
// candidate and for the membrane's identification from data (decoupler_fit.hpp).

#include "hem/model/params.hpp"

namespace hem {

// The membrane's fluid resonance against the upper chamber, Hz; 0 without a decoupler. Rigid:
// sqrt((kd + Ku Ad²) / (ρ ld Ad + mm)) / 2π. Compliant: the lower natural frequency of the holes'
// fluid (ρ ld Ad on Ku Ad² + 1/cb) coupled to the membrane (mm on 1/cb + kd), the track blocked.
double decoupler_resonance_hz(const MountParams& params);

// The fluid length ld that puts rigid membrane `d`'s resonance at `hz` against the chamber of
// `params`, at the membrane's area, stiffness and mass.
double decoupler_length_for(const MountParams& params, const Decoupler& d, double hz);

// Membrane `d` with its inertias (ld and mm) scaled so that its resonance
// (decoupler_resonance_hz) is at `hz` against the chamber of `params`: every natural frequency
// of the path moves by the same factor, rigid or compliant.
Decoupler decoupler_tuned_to(const MountParams& params, Decoupler d, double hz);

// The catalogue's example membrane (rigid): the diagnosis's candidate and hidden decoupler, and
// the decoupler fit's start of that form.
const Decoupler& example_rigid_membrane();

}  // namespace hem
