// The fixed points' curves: one per amplitude, and the properties' differences and uncertainties.
#include "fixed_point_stages.hpp"

#include <numeric>

#include "hem/support/error.hpp"
#include "hem/support/units.hpp"

namespace hem::fixed_point_stages {

bool same(double a, double b, double rel) {
  return std::abs(a - b) <= rel * std::max(std::abs(a), std::abs(b));
}

void check_point(const FrfPoint& p, std::size_t index) {
  const auto bad = [&](const std::string& what) {
    throw InvalidInput("fixed points: point " + std::to_string(index + 1) + " (" +
                       std::to_string(units::m_to_mm(p.amplitude_m)) + " mm, " +
                       std::to_string(p.frequency_hz) + " Hz): " + what);
  };
  if (!std::isfinite(p.amplitude_m) || !(p.amplitude_m > 0)) {
    bad("amplitude must be positive and finite");
  }
  if (!std::isfinite(p.frequency_hz) || !(p.frequency_hz > 0)) {
    bad("frequency must be positive and finite");
  }
  if (!std::isfinite(p.stiffness_n_per_m.real()) || !std::isfinite(p.stiffness_n_per_m.imag())) {
    bad("stiffness is not finite");
  }
  for (const auto& s : {p.k_uncertainty_n_per_m, p.k2_uncertainty_n_per_m}) {
    if (s && (!std::isfinite(*s) || *s < 0)) bad("uncertainty must be finite and non-negative");
  }
}

std::vector<Curve> group_into_curves(std::span<const FrfPoint> points, double rel) {
  std::vector<std::size_t> order(points.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return points[a].amplitude_m < points[b].amplitude_m;
  });
  std::vector<Curve> curves;
  for (std::size_t i = 0; i < order.size();) {
    // Amplitudes within `rel` of the curve's first belong to it (sorted, so a run).
    std::size_t j = i;
    while (j < order.size() &&
           same(points[order[j]].amplitude_m, points[order[i]].amplitude_m, rel)) {
      ++j;
    }
    std::vector<std::size_t> members(order.begin() + static_cast<std::ptrdiff_t>(i),
                                     order.begin() + static_cast<std::ptrdiff_t>(j));
    std::stable_sort(members.begin(), members.end(), [&](std::size_t a, std::size_t b) {
      return points[a].frequency_hz < points[b].frequency_hz;
    });
    Curve curve;
    // The mean amplitude as first + mean deviation: exactly the value when all are equal.
    const double first_amplitude = points[members.front()].amplitude_m;
    double amplitude_sum = 0;
    bool all_sigma = true;
    for (std::size_t m = 0; m < members.size();) {
      // Repeated dwells at one frequency: their mean, its uncertainty sqrt(sum s^2) / n.
      std::size_t n = m;
      std::complex<double> sum = 0;
      double k_var = 0, k2_var = 0;
      while (n < members.size() &&
             same(points[members[n]].frequency_hz, points[members[m]].frequency_hz, rel)) {
        const auto& p = points[members[n]];
        sum += p.stiffness_n_per_m;
        amplitude_sum += p.amplitude_m - first_amplitude;
        if (p.k_uncertainty_n_per_m && p.k2_uncertainty_n_per_m) {
          k_var += *p.k_uncertainty_n_per_m * *p.k_uncertainty_n_per_m;
          k2_var += *p.k2_uncertainty_n_per_m * *p.k2_uncertainty_n_per_m;
        } else {
          all_sigma = false;
        }
        ++n;
      }
      const double count = static_cast<double>(n - m);
      curve.frequency_hz.push_back(points[members[m]].frequency_hz);
      curve.stiffness.push_back(sum / count);
      curve.k_sigma.push_back(std::sqrt(k_var) / count);
      curve.k2_sigma.push_back(std::sqrt(k2_var) / count);
      m = n;
    }
    if (!all_sigma) {
      curve.k_sigma.clear();
      curve.k2_sigma.clear();
    }
    curve.amplitude_m = first_amplitude + amplitude_sum / static_cast<double>(members.size());
    curves.push_back(std::move(curve));
    i = j;
  }
  return curves;
}

double property_sigma(Property property, std::complex<double> K, double frequency_hz,
                      double k_sigma, double k2_sigma) {
  const double k = K.real(), k2 = K.imag(), modulus2 = std::norm(K);
  switch (property) {
    case Property::inphase:
      return k_sigma;
    case Property::quadrature:
      return k2_sigma;
    case Property::modulus:
      return modulus2 > 0 ? std::sqrt(k * k * k_sigma * k_sigma + k2 * k2 * k2_sigma * k2_sigma) /
                                std::sqrt(modulus2)
                          : std::hypot(k_sigma, k2_sigma);
    case Property::loss_angle:
      return modulus2 > 0
                 ? std::sqrt(k2 * k2 * k_sigma * k_sigma + k * k * k2_sigma * k2_sigma) / modulus2
                 : kNaN;
    case Property::damping:
      return k2_sigma / units::hz_to_rad_per_s(frequency_hz);
  }
  return kNaN;
}

double property_difference(Property property, std::complex<double> a, std::complex<double> b,
                           double frequency_hz) {
  if (property == Property::loss_angle) return std::arg(a * std::conj(b));
  return property_value(property, a, frequency_hz) - property_value(property, b, frequency_hz);
}

}  // namespace hem::fixed_point_stages
