#pragma once
// The nonlinear time-domain model of Fan & Lu (2007), Eqs. (16)-(17), driven by
// y1 = Y1 sin(w t):
//     y2'' + (C + xi'_d |y2'| / (2 li)) y2' + wn^2 y2 = wn^2 E y1                  (16)
//     f1 = mr y1'' + kr y1 + br y1' + Ap^2 Ku y1 - Ap Ai Ku y2                      (17)
// extended by the effects of docs/effects.md present in the parameters (MountParams::effects):
// the chambers are written with their pressures, p1 (upper, from the volume change
// V = Ai y2 + Ad xd - Ap y1) and p2 (lower), so that every effect enters where its physics
// does; with no effect the equations are exactly (16)-(17).
// integrated with Boost.Odeint's classic Runge-Kutta stepper on a grid that divides the
// period exactly, started from the equivalent-linear steady state and run until the
// per-period K* has settled. The fundamental of force over displacement is then the exact
// reference that shows what the describing function of Eqs. (18)-(24) misses.

#include <complex>
#include <string>
#include <vector>

#include "hem/model/params.hpp"

namespace hem {

class StepBudget;

// A harmonic of the drive: the displacement is Y1 Im(e^{j w t} + sum c_h e^{j h w t}), c_h
// relative to the fundamental (a servo rig's distortion).
struct DriveHarmonic {
  int order = 2;                      // h >= 2
  std::complex<double> relative = 0;  // c_h, |c_h| <= 0.5
};

struct TimeDomainOptions {
  // Integration steps per excitation period, at least; rounded up to a multiple of
  // samples_per_period. Halving the step from this default changes K* by < 1e-6 relative.
  int min_steps_per_period = 256;
  // Integration steps per period of the fluid's free oscillation (fn), at least: at low
  // excitation frequency the step is set by the track, not by the drive.
  int min_steps_per_natural_period = 128;
  // Integration steps per period of the decoupler membrane against its cage (contact
  // stiffness), at least: the stiffest time scale when the decoupler effect is present.
  int min_steps_per_contact_period = 32;
  // The decoupler membrane's contact with its cage, kc (|xd| - h) beyond the gap, is switched on
  // over this fraction of the gap h from the moment of touching (a C2 ramp, like a rubber
  // membrane's progressive seating; once seated the sharp law with the gap longer by half the
  // band) instead of at a kink: the period map is then smooth, so Newton shooting converges and
  // RK4 keeps its order (for a membrane near the edge of rattling the sharp law took ~9x longer
  // on the Table 3 protocol and left 10 of 174 dwells unsettled). 0: the sharp law.
  double decoupler_contact_smoothing = 0.1;
  // Samples per period in the recorded signals (the paper's rig: 32).
  int samples_per_period = 32;
  // Periods recorded after settling, over which the harmonics are taken (the paper: 32).
  int recorded_periods = 32;
  // Settled when the per-period K* change, extrapolated geometrically to the end of the
  // transient, is below this (relative to |K*|).
  double settle_tolerance_rel = 1e-10;
  // Find the periodic state by Newton shooting on the period map before marching. Without it
  // the dwell settles by marching alone, which at low damping takes hundreds of periods.
  bool shooting = true;
  // Never settle for longer than this many periods; the result then says not converged.
  int max_settle_periods = 20000;
  // Harmonics in the drive (none: the paper's pure sine). K* is the force's fundamental over
  // the displacement's.
  std::vector<DriveHarmonic> drive_harmonics;
  // Harmonics of the force reported (1 = fundamental only).
  int harmonics = 5;
  // Keep the recorded time signals (samples_per_period per period) in the result.
  bool keep_signals = false;
  // Charged with every integrated period when set: the dwell stops with TooCostly once the
  // request it belongs to has used up its steps (not owned; thread-safe, shared by the dwells
  // of one request that run at the same time).
  StepBudget* budget = nullptr;
};

struct TimeSignals {
  std::vector<double> time_s, displacement_m, force_n;
};

struct TimeDomainSummary {
  bool converged = false;        // the settling criterion was met
  int settle_periods = 0;        // periods integrated before recording
  double settle_change_rel = 0;  // the last extrapolated per-period change of K*
  int steps_per_period = 0;      // the integration grid used
  double integration_steps = 0;  // RK4 steps taken, settling and recording
  std::string message;           // why it stopped, for a person
};

struct TimeDomainResult {
  std::complex<double> stiffness_n_per_m;             // fundamental force / displacement
  std::vector<std::complex<double>> force_harmonics;  // complex amplitude of harmonic h at h-1
  double total_harmonic_distortion = 0;               // sqrt(sum_{h>=2} |F_h|^2) / |F_1|
  TimeSignals signals;                                // when options.keep_signals
  TimeDomainSummary summary;
};

// One sine dwell: excitation amplitude Y1 (m) at frequency f (Hz).
// Throws InvalidInput on invalid parameters, options, frequency or amplitude; TooCostly when the
// model's fastest time scale needs more than 5e6 steps a period or `options.budget` runs out;
// NumericalFailure when the result is not finite.
TimeDomainResult simulate_dwell(const MountParams& params, double frequency_hz, double amplitude_m,
                                const TimeDomainOptions& options = {});

// About how many RK4 steps simulate_dwell takes for this dwell, before taking any: the steps a
// period of its grid (the same count simulate_dwell uses, from the fastest time scale) times the
// periods of a typical solve (shooting, settling, recording). For cost budgets: an order of
// magnitude, which a dwell that does not settle by shooting exceeds. Throws like simulate_dwell
// on invalid input.
double estimated_dwell_steps(const MountParams& params, double frequency_hz, double amplitude_m,
                             const TimeDomainOptions& options = {});

}  // namespace hem
