#pragma once
// The model with every effect of docs/effects.md in the frequency domain: one-harmonic balance
// (describing functions) of the time-domain equations of time_domain.hpp, for y1 = Y1 cos wt.
// Each nonlinear element becomes the linear element that passes the same fundamental:
//   quadratic loss |v| v          -> (8 / 3 pi) W v          (W: velocity amplitude; the paper's
//                                                            energy-equivalent damping, Eq. 45)
//   turbulent track friction      -> the fundamental of max(laminar, s Blasius) by quadrature
//   decoupler contact (dead zone) -> kc [1 - (2/pi)(asin r + r sqrt(1 - r^2))], r = h / X
//   entrained air Ku V/(1+|V|/V0) -> Ku N(|V| / V0), N by quadrature
// and the amplitudes the coefficients depend on (track, membrane, chamber volume) are solved
// by Newton on the amplitude map. With no nonlinear effect this is the equivalent-linear model
// (equivalent_linear.hpp), which it then calls; with one it extends that model to the effects
// the equivalent-linear model refuses, at the same level of approximation. What the
// one-harmonic approximation itself misses, the time-domain model shows (diagnosis.hpp).

#include <array>
#include <complex>
#include <optional>

#include "hem/model/equivalent_linear.hpp"
#include "hem/model/params.hpp"

namespace hem {

struct HarmonicBalanceSolution {
  std::complex<double> stiffness_n_per_m;      // K* = F1 / Y1 as measured (sensor lag included)
  std::complex<double> fluid_amplitude_m;      // Y2 (track), complex, y2 = Re(Y2 e^{jwt})
  std::complex<double> decoupler_amplitude_m;  // Xd, 0 without a decoupler
  std::complex<double> membrane_amplitude_m;   // Xm of a compliant membrane (effects.hpp), else Xd
  int iterations = 0;                          // Newton steps on the amplitudes
  // The solved amplitudes (track |Y2|, membrane |Xd|, volume |V|; 0 where a term is absent):
  // a start for the next solve at nearby parameters (HarmonicBalanceModel::solve).
  std::array<double, 3> amplitudes{};
};

class HarmonicBalanceModel {
 public:
  // Throws InvalidInput on invalid parameters.
  explicit HarmonicBalanceModel(const MountParams& params);

  const MountParams& params() const { return params_; }

  // K* at frequency f (Hz) and excitation amplitude Y1 (m). Throws NumericalFailure when the
  // amplitudes do not converge (not seen on the presets' ranges).
  std::complex<double> stiffness(double frequency_hz, double amplitude_m) const;
  // `start`: the amplitudes of a solve at nearby parameters (a fit's previous evaluation), from
  // which Newton starts; where it does not converge from there, the solve starts afresh. The
  // answer is the same to Newton's tolerance (1e-13 of the amplitudes), found in fewer steps.
  HarmonicBalanceSolution solve(double frequency_hz, double amplitude_m,
                                const std::array<double, 3>* start = nullptr) const;

 private:
  MountParams params_;
  TermContributions terms_;
  std::optional<EquivalentLinearModel> linear_;  // when no effect is nonlinear
};

// Fundamental gain of the entrained-air law x / (1 + |x|) at amplitude a: N(a) with
// Ku N(|V|/V0) the describing function of the upper chamber; N(0) = 1, N falls with a.
double entrained_air_gain(double a);

}  // namespace hem
