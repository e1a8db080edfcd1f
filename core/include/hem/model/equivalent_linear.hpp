#pragma once
// The frequency-domain model of Fan & Lu (2007), Eqs. (18)-(24): the quadratic local loss of
// the inertia track replaced by its energy-equivalent linear damping, so that the fluid
// amplitude Y2 appears on both sides of Eq. (23). Y2 is solved exactly here (docs/model.md): the
// equivalent equation
//     Y2^2 [ (1 - l^2)^2 + (C l / wn + D Y2 l^2)^2 ] = (E Y1)^2
// has a strictly rising, convex left side on Y2 >= 0, so Newton started from an upper bound
// converges monotonically; it is safeguarded by the bracket [lower, upper] below.

#include <complex>

#include "hem/model/model_term.hpp"
#include "hem/model/params.hpp"

namespace hem {

// Constants of Eqs. (18)-(23) derived once from the parameters.
struct LinearisedCoefficients {
  double omega_n_rad_per_s = 0;  // wn = sqrt(Ai (Ku + Kl) / (rho li)), Eq. (18)
  double C_per_s = 0;            // laminar friction 32 mu / (rho di^2)
  double D_per_m = 0;            // equivalent local loss 4 Df xi_d / (3 pi li)
  double E = 0;                  // static fluid gain Ap Ku / (Ai (Ku + Kl))
  double kappa = 0;              // Ku / (Ku + Kl)
  double A_n_per_m = 0;          // volume stiffness of the upper chamber, Ap^2 Ku
};

LinearisedCoefficients linearised_coefficients(const MountParams& params);

// Natural frequency of the fluid in the track, fn (Eq. 18), in Hz.
double natural_frequency_hz(const MountParams& params);

// Outcome of the exact amplitude solve, for callers that want the iteration count.
struct FluidAmplitudeSolution {
  double fluid_amplitude_m = 0;  // Y2
  int newton_iterations = 0;
};

class EquivalentLinearModel {
 public:
  explicit EquivalentLinearModel(const MountParams& params);

  const MountParams& params() const { return params_; }
  const LinearisedCoefficients& coefficients() const { return coefficients_; }

  // Y2 for excitation amplitude Y1 (m) at frequency f (Hz): the positive root above, to
  // machine precision.
  FluidAmplitudeSolution solve_fluid_amplitude(double frequency_hz, double amplitude_m) const;

  // Hf = Y2 e^{-j phi2} / Y1 at a given fluid amplitude (Eq. 23).
  std::complex<double> fluid_transfer(double frequency_hz, double fluid_amplitude_m) const;

  // K* (Eq. 24) at a given fluid amplitude, and with the exact Y2.
  std::complex<double> stiffness_at_fluid_amplitude(double frequency_hz,
                                                    double fluid_amplitude_m) const;
  std::complex<double> stiffness(double frequency_hz, double amplitude_m) const;
  // What rubber that softens with amplitude changes in K* at Y1 (0 where no term makes the
  // rubber depend on it): stiffness() is stiffness_at_fluid_amplitude() plus this.
  std::complex<double> rubber_amplitude_change(double frequency_hz, double amplitude_m) const;

 private:
  MountParams params_;
  LinearisedCoefficients coefficients_;
  TermContributions terms_;  // of the terms left after folding mr and Kl in
};

// ---- Closed forms (docs/model.md, Eqs. 25-44) ----

// Y2 at lambda = 1 (Eq. 37), written without cancellation.
double fluid_amplitude_at_resonance(const MountParams& params, double amplitude_m);
// The hydraulic loss factor eta_f at lambda = 1 (Eq. 44).
double hydraulic_loss_factor_at_resonance(const MountParams& params, double amplitude_m);
// K* at lambda = 1: k1 = kr + Ap^2 Ku - mr wn^2, k'1 = wn br + Ap^2 Ku eta_f (Eqs. 38-42).
std::complex<double> stiffness_at_resonance(const MountParams& params, double amplitude_m);

// High-band limit k_inf = kr + Ap^2 Ku (lambda -> infinity, Eq. 30; mr = 0).
double high_band_inphase_limit_n_per_m(const MountParams& params);
// Low-band limit kr + Ap^2 Ku Kl / (Ku + Kl) (lambda -> 0, Eq. 26).
double low_band_inphase_limit_n_per_m(const MountParams& params);

// An amplitude-invariant point of one property: where and at what value.
struct FixedPointLocation {
  double frequency_hz = 0;
  double value = 0;  // SI: N/m for K and k
};

// Q: the in-phase curves of every amplitude cross at f = fn with k = kr + Ap^2 Ku - mr wn^2.
FixedPointLocation q_point(const MountParams& params);
// P: for br = 0 and mr = 0 the modulus curves cross exactly at
// fp = fn sqrt(1 - kappa A / (2 (kr + A))) with K = kr + A (docs/model.md).
FixedPointLocation p_point(const MountParams& params);

// Mean in-phase stiffness of the model over the frequency grid lo:step:hi at one amplitude: what
// the paper's method takes as k_inf (it averaged the measured 50-200 Hz points, Section 2.4).
double mean_inphase_stiffness_n_per_m(const EquivalentLinearModel& model, double amplitude_m,
                                      double lo_hz, double hi_hz, double step_hz);

}  // namespace hem
