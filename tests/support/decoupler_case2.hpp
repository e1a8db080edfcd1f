#pragma once
// The numbers the paper prints for its decoupler mounts (types 2 and 3, Section 2.2.3-2.2.4,
// Fig. 5), computed the same way from a model: the time-domain model (the one the virtual rig,
// and so the dashboard's Fig. 5, uses) at the two Case 2 amplitudes (0.05 and 0.1 mm), the
// modulus averaged over the two, on the Case 2 grid (20-200 Hz in 5 Hz steps, where the paper
// measured) and one step beyond, so that a peak at the grid's end is told from a true one. The
// presets' test (tests/core/model/test_decoupler.cpp) reads them so; the study that identified
// the presets (tests/calibration/search_compliant_membrane.py --check) scores them the same way.

#include <algorithm>
#include <cmath>
#include <complex>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "hem/model/params.hpp"
#include "hem/model/time_domain.hpp"

namespace hem::test {

struct Extremum {
  double f_hz = 0;
  double value = 0;  // N/mm for the modulus, degrees for the loss angle
};

struct DecouplerCase2 {
  std::vector<double> f_hz;                   // 20, 25, ..., 205
  std::vector<double> modulus_n_per_mm;       // |K*| averaged over 0.05 and 0.1 mm
  Extremum second_min;                        // smallest modulus over 100-160 Hz
  Extremum second_peak;                       // largest modulus over 100-200 Hz
  bool peak_inside = false;                   // the modulus falls after it (not a grid end)
  double mean_below_160_n_per_mm = 0;         // over 20-155 Hz (type 2's printed mean)
  double mean_n_per_mm = 0, sd_n_per_mm = 0;  // over the Case 2 grid, 20-200 Hz (type 3's)
  bool converged = true;                      // every dwell settled
};

// K* (N/m) at a frequency (Hz) and amplitude (m); false in `settled` when it did not settle.
using StiffnessModel = std::function<std::complex<double>(double, double, bool& settled)>;

inline StiffnessModel time_domain_model(const MountParams& params,
                                        const TimeDomainOptions& options = {}) {
  return [params, options](double f_hz, double a_m, bool& settled) {
    const auto r = simulate_dwell(params, f_hz, a_m, options);
    settled = r.summary.converged;
    return r.stiffness_n_per_m;
  };
}

inline DecouplerCase2 decoupler_case2(const StiffnessModel& model) {
  DecouplerCase2 out;
  for (int f = 20; f <= 205; f += 5) {
    double sum = 0;
    for (const double a_mm : {0.05, 0.1}) {
      bool settled = true;
      sum += std::abs(model(f, a_mm * 1e-3, settled)) / 1e3;
      out.converged = out.converged && settled;
    }
    out.f_hz.push_back(f);
    out.modulus_n_per_mm.push_back(sum / 2);
  }
  out.second_min.value = 1e300;
  double n_low = 0, n_grid = 0, sum_sq = 0;
  for (std::size_t i = 0; i < out.f_hz.size(); ++i) {
    const double f = out.f_hz[i], k = out.modulus_n_per_mm[i];
    if (f >= 100 && f <= 160 && k < out.second_min.value) out.second_min = {f, k};
    if (f >= 100 && f <= 200 && k > out.second_peak.value) {
      out.second_peak = {f, k};
      out.peak_inside = k > out.modulus_n_per_mm[i + 1];
    }
    if (f < 160) {
      out.mean_below_160_n_per_mm += k;
      ++n_low;
    }
    if (f <= 200) {
      out.mean_n_per_mm += k;
      sum_sq += k * k;
      ++n_grid;
    }
  }
  out.mean_below_160_n_per_mm /= n_low;
  out.mean_n_per_mm /= n_grid;
  out.sd_n_per_mm = std::sqrt(
      std::max(0.0, (sum_sq - n_grid * out.mean_n_per_mm * out.mean_n_per_mm) / (n_grid - 1)));
  return out;
}

// The largest loss angle (degrees) under Case 1 (2-50 Hz, 0.4-1.0 mm), the frequency averaged
// over the four amplitudes' curves on a 1 Hz grid from 5 to 30 Hz (the track's resonance, where
// the peak is).
inline Extremum case1_peak_loss_angle(const StiffnessModel& model) {
  Extremum peak;
  for (int f = 5; f <= 30; ++f) {
    double sum = 0;
    for (const double a_mm : {0.4, 0.6, 0.8, 1.0}) {
      bool settled = true;
      const auto k = model(f, a_mm * 1e-3, settled);
      sum += std::atan2(k.imag(), k.real()) * 180.0 / 3.14159265358979323846;
    }
    if (sum / 4 > peak.value) peak = {static_cast<double>(f), sum / 4};
  }
  return peak;
}

}  // namespace hem::test
