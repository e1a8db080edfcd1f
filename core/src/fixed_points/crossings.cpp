// The crossings of one pair of curves, one property.
#include "fixed_point_stages.hpp"

namespace hem::fixed_point_stages {

namespace {

// The crossing from a local polynomial fit of the difference over points [lo, hi) of the
// series, bracketed by its points a < b; straight line between a and b where the fit does not
// change sign there. `pooled` is the scatter of a series without stated uncertainties.
Crossing polynomial_crossing(const PairSeries& s, std::size_t lo, std::size_t hi, std::size_t a,
                             std::size_t b, double pooled, const FixedPointOptions& options) {
  const bool stated = !s.sigma.empty();
  const auto point_sigma = [&](std::size_t i) {
    if (stated) return s.sigma[i];
    return std::isfinite(pooled) ? pooled : 0.0;
  };
  // The mean's scatter is half the difference's when the two curves' noise is independent.
  std::vector<double> mean_sigma = s.sigma;
  for (double& sigma : mean_sigma)
    sigma *= 0.5;
  const int max_degree = static_cast<int>(hi - lo) - 1 - (stated ? 0 : 1);
  const int d = std::clamp(options.fit_degree, 1, std::max(1, max_degree));
  const std::span<const double> sigma_d =
      stated ? std::span<const double>(s.sigma) : std::span<const double>{};
  const std::span<const double> sigma_m =
      stated ? std::span<const double>(mean_sigma) : std::span<const double>{};
  const auto fit_d = fit_polynomial(s.frequency_hz, s.difference, sigma_d, lo, hi, d);
  const auto fit_m = fit_polynomial(s.frequency_hz, s.mean, sigma_m, lo, hi, d);
  const double f_a = s.frequency_hz[a], f_b = s.frequency_hz[b];
  Crossing c;
  double slope = 0, difference_sd = kNaN;
  if ((fit_d.value(f_a) > 0) != (fit_d.value(f_b) > 0)) {
    c.frequency_hz = bracketed_root([&](double f) { return fit_d.value(f); }, f_a, f_b);
    slope = fit_d.derivative(c.frequency_hz);
    difference_sd = fit_d.value_sd(c.frequency_hz);
  } else {
    // The fit does not change sign across the bracket (a wiggle of a few points):
    // straight line between the two significant points.
    const double t = s.difference[a] / (s.difference[a] - s.difference[b]);
    c.frequency_hz = f_a + t * (f_b - f_a);
    slope = (s.difference[b] - s.difference[a]) / (f_b - f_a);
    const double sa = point_sigma(a), sb = point_sigma(b);
    difference_sd = std::hypot((1 - t) * sa, t * sb);
  }
  c.slope_difference_per_hz = slope;
  c.frequency_uncertainty_hz = slope != 0 ? difference_sd / std::abs(slope) : kNaN;
  c.value = fit_m.value(c.frequency_hz);
  c.value_uncertainty = std::hypot(fit_m.value_sd(c.frequency_hz),
                                   fit_m.derivative(c.frequency_hz) * c.frequency_uncertainty_hz);
  return c;
}

}  // namespace

PairCrossings crossings_of_series(const PairSeries& s, Property property, const Curve& curve_a,
                                  const Curve& curve_b, const FixedPointOptions& options) {
  const double amplitude_a_m = curve_a.amplitude_m, amplitude_b_m = curve_b.amplitude_m;
  PairCrossings result;
  const std::size_t n = s.frequency_hz.size();
  if (n < 2) return result;
  const bool stated = !s.sigma.empty();
  const int degree = std::max(1, options.fit_degree);
  const double pooled = stated ? kNaN : scatter_sd(s.frequency_hz, s.difference, degree);
  const auto point_sigma = [&](std::size_t i) {
    if (stated) return s.sigma[i];
    return std::isfinite(pooled) ? pooled : 0.0;
  };
  const auto sign_of = [&](std::size_t i) {
    const double threshold = options.significance_sigma * point_sigma(i);
    if (s.difference[i] > threshold) return 1;
    if (s.difference[i] < -threshold) return -1;
    return 0;
  };

  // Runs of significant points of one sign (insignificant points between them do not break a
  // run). A run shorter than min_points_per_side is a noise excursion, not a side of a
  // crossing; the long runs that remain alternate in sign at the crossings.
  struct Run {
    int sign;
    std::size_t first, last, count;
  };
  std::vector<Run> runs;
  for (std::size_t i = 0; i < n; ++i) {
    const int sign = sign_of(i);
    if (sign == 0) continue;
    if (!runs.empty() && runs.back().sign == sign) {
      runs.back().last = i;
      ++runs.back().count;
    } else {
      runs.push_back({sign, i, i, 1});
    }
  }
  std::vector<Run> sides;
  for (const auto& run : runs) {
    if (static_cast<int>(run.count) < options.min_points_per_side) continue;
    if (!sides.empty() && sides.back().sign == run.sign) {
      sides.back().last = run.last;
      sides.back().count += run.count;
    } else {
      sides.push_back(run);
    }
  }
  for (std::size_t r = 1; r < sides.size(); ++r) {
    const std::size_t a = sides[r - 1].last, b = sides[r].first;
    if (static_cast<int>(b - a - 1) > options.max_coincident_points) {
      ++result.coincident_stretches;
      continue;
    }
    // Fit the difference over the bracket and fit_points_per_side beyond its ends.
    const auto side = static_cast<std::size_t>(std::max(0, options.fit_points_per_side - 1));
    const std::size_t lo = a >= side ? a - side : 0;
    const std::size_t hi = std::min(n, b + side + 1);
    const double f_a = s.frequency_hz[a], f_b = s.frequency_hz[b];
    std::optional<Crossing> found;
    if (options.rational_fit) {
      const double f_lo = s.frequency_hz[lo], f_hi = s.frequency_hz[hi - 1];
      const auto [a_lo, a_hi] = curve_window(curve_a, f_lo, f_hi);
      const auto [b_lo, b_hi] = curve_window(curve_b, f_lo, f_hi);
      const auto fit_a = fit_rational(curve_a, a_lo, a_hi);
      const auto fit_b = fit_rational(curve_b, b_lo, b_hi);
      if (fit_a && fit_b) found = rational_crossing(*fit_a, *fit_b, property, f_a, f_b);
    }
    if (!found) found = polynomial_crossing(s, lo, hi, a, b, stated ? kNaN : pooled, options);
    Crossing c = *found;
    // Too shallow to place: the curves run nearly parallel there, within noise of each other.
    const double step = (f_b - f_a) / static_cast<double>(b - a);
    if (c.frequency_uncertainty_hz > options.max_frequency_uncertainty_per_step * step) {
      ++result.shallow_crossings;
      continue;
    }
    c.property = property;
    c.amplitude_a_m = amplitude_a_m;
    c.amplitude_b_m = amplitude_b_m;
    result.crossings.push_back(c);
  }
  return result;
}

PairSeries pair_series(const Curve& a, const Curve& b, Property property, double rel) {
  PairSeries s;
  const bool stated = !a.k_sigma.empty() && !b.k_sigma.empty();
  for (std::size_t i = 0, j = 0; i < a.frequency_hz.size() && j < b.frequency_hz.size();) {
    const double fa = a.frequency_hz[i], fb = b.frequency_hz[j];
    if (same(fa, fb, rel)) {
      const double f = 0.5 * (fa + fb);
      const double d = property_difference(property, a.stiffness[i], b.stiffness[j], f);
      s.index_a.push_back(i);
      s.index_b.push_back(j);
      s.frequency_hz.push_back(f);
      s.difference.push_back(d);
      s.mean.push_back(property_value(property, b.stiffness[j], f) + 0.5 * d);
      if (stated) {
        s.sigma.push_back(
            std::hypot(property_sigma(property, a.stiffness[i], f, a.k_sigma[i], a.k2_sigma[i]),
                       property_sigma(property, b.stiffness[j], f, b.k_sigma[j], b.k2_sigma[j])));
      }
      ++i;
      ++j;
    } else if (fa < fb) {
      ++i;
    } else {
      ++j;
    }
  }
  return s;
}

}  // namespace hem::fixed_point_stages
