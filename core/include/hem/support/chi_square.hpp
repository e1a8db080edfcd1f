#pragma once
// The central 99 % band of a reduced chi-square (chi2_nu / nu): where a sum of nu squared
// standard normal residuals, divided by nu, lies in 99 % of data sets. Used wherever hem says
// "within the noise": the diagnosis's baseline, the FRF estimate's check of the noise's colour.

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace hem {

// Wilson-Hilferty's cube-root normal approximation, within 1e-3 of the exact band above 30
// degrees of freedom. [0, inf) for nu <= 0.
inline std::pair<double, double> reduced_chi_square_band_99(double nu) {
  if (!(nu > 0)) return {0.0, std::numeric_limits<double>::infinity()};
  constexpr double kZ = 2.5758293035489004;  // the normal distribution's 99.5 % quantile
  const double c = 2.0 / (9.0 * nu);
  const auto at = [&](double q) { return std::pow(1.0 - c + q * std::sqrt(c), 3); };
  return {std::max(0.0, at(-kZ)), at(kZ)};
}

}  // namespace hem
