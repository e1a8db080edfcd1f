#pragma once
// What a sine-dwell test produces: the time signals of one dwell, and dynamic-stiffness points
// (measured, reduced from signals, or simulated). SI units.

#include <complex>
#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace hem {

// One dwell of a hem-timeseries file: consecutive rows with the same commanded amplitude and
// frequency, in time order.
struct DwellSignals {
  double amplitude_m = 0;   // commanded displacement amplitude
  double frequency_hz = 0;  // excitation frequency
  std::vector<double> time_s, displacement_m, force_n;
  std::size_t first_line = 0;  // 1-based line of the dwell's first row in its file (0: not a file)
};

// One dynamic-stiffness point: K* at (amplitude, frequency), with what is known of its quality.
struct FrfPoint {
  double amplitude_m = 0;
  double frequency_hz = 0;
  std::complex<double> stiffness_n_per_m;
  std::optional<double> k_uncertainty_n_per_m;   // standard uncertainty of k = Re K*
  std::optional<double> k2_uncertainty_n_per_m;  // standard uncertainty of k' = Im K*
  std::optional<double> thd;                     // total harmonic distortion of the force
  std::optional<double> displacement_thd;        // ...of the displacement (the drive's distortion)
  std::optional<double> force_drift_n;           // change of the force's mean over the dwell
  // The drive's harmonics 2, 3, ... relative to its fundamental, in the time-domain model's form
  // (DriveHarmonic: y = Y1 Im(e^{j w t} + sum c_h e^{j h w t})), where the displacement's
  // harmonics 2-5 above its noise make more than 0.1 % of its fundamental: the model of this
  // dwell is then driven as it was (empty: a pure sine).
  std::vector<std::complex<double>> drive_harmonics;
  std::optional<double> n_periods;  // periods the point was taken over
  // Where in its test the dwell was measured: -1/2 the first dwell, 1/2 the last (the diagnosis
  // sets it from the points' order where it is not given).
  std::optional<double> test_position;
  std::vector<std::string> flags;       // quality flags (see signal.hpp)
  std::map<std::string, double> extra;  // further columns, by column name (unit in name)
};

// `points`, taken to be in the order they were measured, each given its test_position (-1/2 the
// first, 1/2 the last) where it has none: the drift through the test (test_drift) is fitted on
// these positions.
inline std::vector<FrfPoint> with_test_positions(std::vector<FrfPoint> points) {
  const std::size_t n = points.size();
  for (std::size_t i = 0; i < n; ++i) {
    auto& position = points[i].test_position;
    if (!position) position = n > 1 ? static_cast<double>(i) / static_cast<double>(n - 1) - 0.5 : 0;
  }
  return points;
}

}  // namespace hem
