#pragma once
// The periodic steady state of the time-domain model (time_domain.hpp, every effect of
// docs/effects.md) in the frequency domain: a multi-harmonic balance with alternating
// frequency-time (AFT). For y1 = Y1 cos wt the unknowns are the Fourier coefficients of the
// fluid's states, track y2 and decoupler xd,
//     y2(t) = sum_k a_k cos kwt + b_k sin kwt,   k = 1, 3, ..., H,
// only odd harmonics: every law of the model is odd (|v| v, the Blasius friction, the
// membrane's contact, the entrained air), so the steady state keeps the drive's half-wave
// symmetry x(t + T/2) = -x(t). The accelerations are evaluated on a time grid of the half
// period by the same code the time-domain integration uses (mount_dynamics.hpp) and projected
// back onto the harmonics; Newton on the balance y2'' = a(y2, y2', xd, xd', t) with the
// Jacobian assembled from the pointwise derivatives through the same tables. The rubber (Maxwell
// elements included) is linear and the drive a pure sine, so its force is exact in closed form.
//
// H is chosen by continuation: start from the one-harmonic balance (harmonic_balance.hpp) at
// H = first_harmonics, then H -> 2H + 1 from the converged coefficients until K* changes by
// less than `convergence_rel` relative, up to max_harmonics. K* is the fundamental of the
// measured force (drive-point mass and sensor lag included) over the displacement's, as the
// time-domain model defines it, without its transient, its RK4 grid or its recording.

#include <complex>
#include <vector>

#include "hem/model/harmonic_balance.hpp"
#include "hem/model/params.hpp"

namespace hem {

struct MultiHarmonicBalanceOptions {
  // Highest harmonic of the first solve and the cap of the continuation H -> 2H + 1 (odd).
  int first_harmonics = 7;
  int max_harmonics = 255;
  // Converged when K* changes by less than this (relative to |K*|) from one H to the next.
  double convergence_rel = 1e-5;
  // Time samples per harmonic over the period (the grid has samples_per_harmonic (H + 1)
  // points, evaluated on its first half): oversampled for the contact's and the losses' kinks.
  int samples_per_harmonic = 8;
  // ... and at least this many per period of the decoupler membrane on its cage (its fastest
  // motion, TimeDomainOptions::min_steps_per_contact_period): the contact's force is projected
  // from a grid that resolves it, whatever H.
  int samples_per_contact_period = 32;
  // The decoupler's contact law, as TimeDomainOptions::decoupler_contact_smoothing (the same
  // default, so that both solve the same model).
  double decoupler_contact_smoothing = 0.1;
  int max_newton_iterations = 40;
};

struct MultiHarmonicBalanceSolution {
  std::complex<double> stiffness_n_per_m;               // K* = F1 / Y1 as measured
  std::complex<double> one_harmonic_stiffness_n_per_m;  // the start's (describing functions)
  // Complex amplitude of force harmonic h at h-1 (even ones 0) in the time domain's convention,
  // y1 = Y1 sin wt (TimeDomainResult::force_harmonics), up to `harmonics`.
  std::vector<std::complex<double>> force_harmonics;
  double total_harmonic_distortion = 0;  // sqrt(sum_{h>=2} |F_h|^2) / |F_1|
  int harmonics = 0;                     // the highest harmonic H of the accepted solve
  double change_rel = 0;                 // |K*_H - K*_previous H| / |K*_H|
  bool converged = false;                // change_rel < convergence_rel before max_harmonics
  int newton_iterations = 0;             // over the whole continuation
};

// Re-entrant: solve() reads only the model; call it from any number of threads.
class MultiHarmonicBalanceModel {
 public:
  // Throws InvalidInput on invalid parameters or options.
  explicit MultiHarmonicBalanceModel(const MountParams& params,
                                     const MultiHarmonicBalanceOptions& options = {});

  const MountParams& params() const { return params_; }
  const HarmonicBalanceModel& one_harmonic() const { return one_harmonic_; }

  // One sine dwell: excitation amplitude Y1 (m) at frequency f (Hz). Throws InvalidInput on an
  // invalid frequency or amplitude, NumericalFailure when Newton does not converge at some H or
  // the result is not finite, TooCostly when the contact would need over 2^20 samples a period.
  MultiHarmonicBalanceSolution solve(double frequency_hz, double amplitude_m) const;
  std::complex<double> stiffness(double frequency_hz, double amplitude_m) const;

 private:
  MountParams params_;
  MultiHarmonicBalanceOptions options_;
  HarmonicBalanceModel one_harmonic_;
};

}  // namespace hem
