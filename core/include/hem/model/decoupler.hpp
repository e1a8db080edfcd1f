#pragma once
// The decoupler membrane's fluid resonance (core/src/effects/decoupler.cpp), for the effect's
// candidate and for the membrane's identification from data (decoupler_fit.hpp).

#include "hem/model/params.hpp"

namespace hem {

// The membrane's fluid resonance against the upper chamber, sqrt((kd + Ku Ad²) / (ρ ld Ad)) / 2π,
// Hz; 0 without a decoupler.
double decoupler_resonance_hz(const MountParams& params);

// The fluid length ld that puts membrane `d`'s resonance at `hz` against the chamber of
// `params`, at the membrane's area and stiffness.
double decoupler_length_for(const MountParams& params, const Decoupler& d, double hz);

}  // namespace hem
