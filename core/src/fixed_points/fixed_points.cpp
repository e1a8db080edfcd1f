#include "hem/fixed_points/fixed_points.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <optional>
#include <sstream>
#include <utility>

#include "hem/model/equivalent_linear.hpp"
#include "hem/model/model_term.hpp"
#include "hem/support/error.hpp"
#include "hem/support/units.hpp"

namespace hem {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// ---- Curves ----

// One amplitude's points, sorted by frequency, duplicates of a frequency averaged.
struct Curve {
  double amplitude_m = 0;
  std::vector<double> frequency_hz;
  std::vector<std::complex<double>> stiffness;
  // Standard uncertainties of k and k' per point; empty when any point lacks them.
  std::vector<double> k_sigma, k2_sigma;
};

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

// Standard uncertainty of a property from those of k and k', to first order.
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

// value_a - value_b; the loss angle's difference is taken on the circle, arg(Ka / Kb).
double property_difference(Property property, std::complex<double> a, std::complex<double> b,
                           double frequency_hz) {
  if (property == Property::loss_angle) return std::arg(a * std::conj(b));
  return property_value(property, a, frequency_hz) - property_value(property, b, frequency_hz);
}

// ---- Local weighted polynomial fit ----

struct PolynomialFit {
  double centre_hz = 0, scale_hz = 1;  // u = (f - centre) / scale
  Eigen::VectorXd coefficients;        // in powers of u
  Eigen::MatrixXd covariance;          // of the coefficients
  bool has_covariance = false;
  double residual_sd = kNaN;  // unweighted fits: the scatter about the fit (NaN at zero dof)

  double value(double f) const {
    const double u = (f - centre_hz) / scale_hz;
    double v = 0;
    for (Eigen::Index i = coefficients.size() - 1; i >= 0; --i)
      v = v * u + coefficients[i];
    return v;
  }
  double derivative(double f) const {
    const double u = (f - centre_hz) / scale_hz;
    double v = 0;
    for (Eigen::Index i = coefficients.size() - 1; i >= 1; --i)
      v = v * u + static_cast<double>(i) * coefficients[i];
    return v / scale_hz;
  }
  // Standard deviation of value(f) from the coefficients' covariance.
  double value_sd(double f) const {
    if (!has_covariance) return kNaN;
    const double u = (f - centre_hz) / scale_hz;
    Eigen::VectorXd g(coefficients.size());
    double power = 1;
    for (Eigen::Index i = 0; i < g.size(); ++i, power *= u)
      g[i] = power;
    return std::sqrt(std::max(0.0, g.dot(covariance * g)));
  }
};

// Least squares of y over x[lo..hi) with a polynomial of `degree`, weighted by 1/sigma when
// sigma is given (covariance then from sigma), else unweighted (covariance from the scatter).
PolynomialFit fit_polynomial(std::span<const double> x, std::span<const double> y,
                             std::span<const double> sigma, std::size_t lo, std::size_t hi,
                             int degree) {
  const auto n = static_cast<Eigen::Index>(hi - lo);
  const Eigen::Index terms = degree + 1;
  PolynomialFit fit;
  fit.centre_hz = 0.5 * (x[lo] + x[hi - 1]);
  fit.scale_hz = std::max(0.5 * (x[hi - 1] - x[lo]), 1e-300);
  Eigen::MatrixXd design(n, terms);
  Eigen::VectorXd rhs(n);
  const bool weighted = !sigma.empty();
  for (Eigen::Index r = 0; r < n; ++r) {
    const std::size_t i = lo + static_cast<std::size_t>(r);
    const double w = weighted && sigma[i] > 0 ? 1.0 / sigma[i] : 1.0;
    const double u = (x[i] - fit.centre_hz) / fit.scale_hz;
    double power = 1;
    for (Eigen::Index c = 0; c < terms; ++c, power *= u)
      design(r, c) = w * power;
    rhs[r] = w * y[i];
  }
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(design);
  fit.coefficients = qr.solve(rhs);
  const Eigen::MatrixXd normal = design.transpose() * design;
  const Eigen::MatrixXd inverse = normal.ldlt().solve(Eigen::MatrixXd::Identity(terms, terms));
  const Eigen::Index dof = n - terms;
  if (weighted) {
    fit.covariance = inverse;
    fit.has_covariance = std::all_of(sigma.begin() + static_cast<std::ptrdiff_t>(lo),
                                     sigma.begin() + static_cast<std::ptrdiff_t>(hi),
                                     [](double s) { return s > 0; });
  } else if (dof > 0) {
    const double rss = (design * fit.coefficients - rhs).squaredNorm();
    fit.residual_sd = std::sqrt(rss / static_cast<double>(dof));
    fit.covariance = inverse * (rss / static_cast<double>(dof));
    fit.has_covariance = true;
  }
  return fit;
}

// The noise of a series without stated uncertainties: the median over sliding windows of the
// scatter about a local cubic, corrected for the median of chi^2 (a robust pooled estimate:
// windows across a sharp resonance, where the cubic misfits, do not dominate it).
double scatter_sd(std::span<const double> x, std::span<const double> y, int degree) {
  const std::size_t window = static_cast<std::size_t>(degree) + 3;  // 2 degrees of freedom
  if (x.size() < window) return kNaN;
  std::vector<double> variances;
  for (std::size_t lo = 0; lo + window <= x.size(); ++lo) {
    const auto fit = fit_polynomial(x, y, {}, lo, lo + window, degree);
    variances.push_back(fit.residual_sd * fit.residual_sd);
  }
  auto middle = variances.begin() + static_cast<std::ptrdiff_t>(variances.size() / 2);
  std::nth_element(variances.begin(), middle, variances.end());
  // Median of chi^2_k / k, Wilson-Hilferty: (1 - 2 / (9k))^3; k = 2.
  constexpr double kDof = 2;
  const double median_ratio = std::pow(1 - 2 / (9 * kDof), 3);
  return std::sqrt(*middle / median_ratio);
}

// A root of `g` in [lo, hi] where g changes sign (bisection to the last bit).
template <typename Function>
double bracketed_root(Function&& g, double lo, double hi) {
  double g_lo = g(lo);
  for (int i = 0; i < 200 && hi - lo > 4 * std::numeric_limits<double>::epsilon() * std::abs(hi);
       ++i) {
    const double mid = 0.5 * (lo + hi);
    const double g_mid = g(mid);
    if (g_mid == 0) return mid;
    if ((g_mid > 0) == (g_lo > 0)) {
      lo = mid;
      g_lo = g_mid;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}

// ---- Local rational fit of one curve ----

// d property / d(Re K, Im K): first-order propagation from k and k' to the other properties.
std::array<double, 2> property_gradient(Property property, std::complex<double> K,
                                        double frequency_hz) {
  const double k = K.real(), k2 = K.imag(), modulus2 = std::norm(K);
  switch (property) {
    case Property::inphase:
      return {1, 0};
    case Property::quadrature:
      return {0, 1};
    case Property::modulus:
      return modulus2 > 0 ? std::array<double, 2>{k / std::sqrt(modulus2), k2 / std::sqrt(modulus2)}
                          : std::array<double, 2>{0, 0};
    case Property::loss_angle:
      return modulus2 > 0 ? std::array<double, 2>{-k2 / modulus2, k / modulus2}
                          : std::array<double, 2>{0, 0};
    case Property::damping:
      return {0, 1 / units::hz_to_rad_per_s(frequency_hz)};
  }
  return {0, 0};
}

// K*(s) = (n0 + n1 s + n2 s^2 + n3 s^3) / (1 + d1 s + d2 s^2), s = j f / f_c, real
// coefficients: the form of Eq. (24) with the fluid's equivalent damping g held constant over a
// few points (the rubber's j w br gives the s^3 term). It follows the track resonance that a
// polynomial in f cannot on a 2 Hz grid; g's drift with frequency is what it leaves out.
struct RationalFit {
  static constexpr int kTerms = 6;
  double centre_hz = 1;
  Eigen::Matrix<double, kTerms, 1> theta;
  Eigen::Matrix<double, kTerms, kTerms> covariance;
  bool has_covariance = false;

  std::complex<double> s_of(double f) const { return {0.0, f / centre_hz}; }
  std::complex<double> numerator(std::complex<double> s) const {
    return theta[0] + s * (theta[1] + s * (theta[2] + s * theta[3]));
  }
  std::complex<double> denominator(std::complex<double> s) const {
    return 1.0 + s * (theta[4] + s * theta[5]);
  }
  std::complex<double> stiffness(double f) const {
    const auto s = s_of(f);
    return numerator(s) / denominator(s);
  }
  // dK/d theta at f.
  std::array<std::complex<double>, kTerms> gradient(double f) const {
    const auto s = s_of(f);
    const auto D = denominator(s);
    const auto K = numerator(s) / D;
    return {1.0 / D, s / D, s * s / D, s * s * s / D, -K * s / D, -K * s * s / D};
  }
  // Standard deviation of a property of the fitted K* at f.
  double property_sd(Property property, double f) const {
    if (!has_covariance) return kNaN;
    const auto g = property_gradient(property, stiffness(f), f);
    const auto dK = gradient(f);
    Eigen::Matrix<double, kTerms, 1> v;
    for (int i = 0; i < kTerms; ++i)
      v[i] = g[0] * dK[static_cast<std::size_t>(i)].real() +
             g[1] * dK[static_cast<std::size_t>(i)].imag();
    return std::sqrt(std::max(0.0, v.dot(covariance * v)));
  }
};

// Fits points [lo, hi) of a curve by Sanathanan-Koerner iteration (Levy's linearisation
// reweighted by the previous denominator), rows weighted by 1/sigma of k and k' where stated.
// nullopt when there are fewer equations than unknowns or the fit has a pole in the window.
std::optional<RationalFit> fit_rational(const Curve& curve, std::size_t lo, std::size_t hi) {
  constexpr int kTerms = RationalFit::kTerms;
  const auto n = static_cast<Eigen::Index>(hi - lo);
  if (2 * n < kTerms + 2) return std::nullopt;
  const bool stated = !curve.k_sigma.empty();
  RationalFit fit;
  fit.centre_hz = 0.5 * (curve.frequency_hz[lo] + curve.frequency_hz[hi - 1]);
  double scale = 0;
  for (std::size_t i = lo; i < hi; ++i)
    scale = std::max(scale, std::abs(curve.stiffness[i]));
  if (!(scale > 0)) return std::nullopt;
  const auto weights = [&](std::size_t i) {
    if (!stated) return std::array<double, 2>{1 / scale, 1 / scale};
    const double wk = curve.k_sigma[i] > 0 ? 1 / curve.k_sigma[i] : 1 / scale;
    const double wk2 = curve.k2_sigma[i] > 0 ? 1 / curve.k2_sigma[i] : 1 / scale;
    return std::array<double, 2>{wk, wk2};
  };
  Eigen::MatrixXd A(2 * n, kTerms);
  Eigen::VectorXd b(2 * n);
  fit.theta.setZero();
  for (int iteration = 0; iteration < 4; ++iteration) {
    for (Eigen::Index r = 0; r < n; ++r) {
      const std::size_t i = lo + static_cast<std::size_t>(r);
      const auto s = fit.s_of(curve.frequency_hz[i]);
      const auto K = curve.stiffness[i];
      const auto D = iteration == 0 ? std::complex<double>(1) : fit.denominator(s);
      const std::array<std::complex<double>, kTerms> row{1.0 / D,       s / D,      s * s / D,
                                                         s * s * s / D, -K * s / D, -K * s * s / D};
      const auto w = weights(i);
      for (int c = 0; c < kTerms; ++c) {
        A(2 * r, c) = w[0] * row[static_cast<std::size_t>(c)].real();
        A(2 * r + 1, c) = w[1] * row[static_cast<std::size_t>(c)].imag();
      }
      b[2 * r] = w[0] * (K / D).real();
      b[2 * r + 1] = w[1] * (K / D).imag();
    }
    fit.theta = A.colPivHouseholderQr().solve(b);
    if (!fit.theta.allFinite()) return std::nullopt;
  }
  // A pole in (or near) the window is not a mount's curve.
  const double f_lo = curve.frequency_hz[lo], f_hi = curve.frequency_hz[hi - 1];
  for (int k = 0; k <= 32; ++k) {
    const double f = f_lo + (f_hi - f_lo) * k / 32.0;
    if (std::abs(fit.denominator(fit.s_of(f))) < 1e-3) return std::nullopt;
  }
  // Covariance from the Jacobian of the nonlinear residual at the solution.
  Eigen::MatrixXd J(2 * n, kTerms);
  double rss = 0;
  for (Eigen::Index r = 0; r < n; ++r) {
    const std::size_t i = lo + static_cast<std::size_t>(r);
    const auto g = fit.gradient(curve.frequency_hz[i]);
    const auto w = weights(i);
    const auto residual = fit.stiffness(curve.frequency_hz[i]) - curve.stiffness[i];
    rss += std::pow(w[0] * residual.real(), 2) + std::pow(w[1] * residual.imag(), 2);
    for (int c = 0; c < kTerms; ++c) {
      J(2 * r, c) = w[0] * g[static_cast<std::size_t>(c)].real();
      J(2 * r + 1, c) = w[1] * g[static_cast<std::size_t>(c)].imag();
    }
  }
  const Eigen::Matrix<double, kTerms, kTerms> normal = J.transpose() * J;
  const Eigen::FullPivLU<Eigen::Matrix<double, kTerms, kTerms>> lu(normal);
  const auto dof = 2 * n - kTerms;
  if (lu.isInvertible() && (stated || dof > 0)) {
    fit.covariance = lu.inverse();
    if (!stated) fit.covariance *= rss / static_cast<double>(dof);
    fit.has_covariance = fit.covariance.allFinite();
  }
  return fit;
}

// Indices [lo, hi) of the points of `curve` within [f_lo, f_hi].
std::pair<std::size_t, std::size_t> curve_window(const Curve& curve, double f_lo, double f_hi) {
  const auto& f = curve.frequency_hz;
  const auto lo = static_cast<std::size_t>(std::lower_bound(f.begin(), f.end(), f_lo) - f.begin());
  const auto hi = static_cast<std::size_t>(std::upper_bound(f.begin(), f.end(), f_hi) - f.begin());
  return {lo, hi};
}

// The crossing of one property of two local rational fits within [f_a, f_b], with its
// uncertainty from both fits' covariances; nullopt when the fits do not cross there.
std::optional<Crossing> rational_crossing(const RationalFit& fa, const RationalFit& fb,
                                          Property property, double f_a, double f_b) {
  const auto difference = [&](double f) {
    return property_difference(property, fa.stiffness(f), fb.stiffness(f), f);
  };
  if ((difference(f_a) > 0) == (difference(f_b) > 0)) return std::nullopt;
  Crossing c;
  c.frequency_hz = bracketed_root(difference, f_a, f_b);
  const double f = c.frequency_hz, h = 1e-6 * (f_b - f_a);
  const double slope = (difference(f + h) - difference(f - h)) / (2 * h);
  c.slope_difference_per_hz = slope;
  const auto Ka = fa.stiffness(f), Kb = fb.stiffness(f);
  c.value = property_value(property, Kb, f) + 0.5 * property_difference(property, Ka, Kb, f);
  const double sd_a = fa.property_sd(property, f), sd_b = fb.property_sd(property, f);
  c.frequency_uncertainty_hz = slope != 0 ? std::hypot(sd_a, sd_b) / std::abs(slope) : kNaN;
  const auto mean = [&](double x) {
    const auto A = fa.stiffness(x), B = fb.stiffness(x);
    return property_value(property, B, x) + 0.5 * property_difference(property, A, B, x);
  };
  const double mean_slope = (mean(f + h) - mean(f - h)) / (2 * h);
  c.value_uncertainty =
      std::hypot(0.5 * std::hypot(sd_a, sd_b), mean_slope * c.frequency_uncertainty_hz);
  return c;
}

// ---- Crossings of one pair of curves, one property ----

struct PairSeries {
  std::vector<std::size_t> index_a, index_b;  // of each common frequency in the two curves
  std::vector<double> frequency_hz;
  std::vector<double> difference;  // value_a - value_b
  std::vector<double> mean;        // (value_a + value_b) / 2
  std::vector<double> sigma;       // of the difference; empty: not stated
};

struct PairCrossings {
  std::vector<Crossing> crossings;
  int shallow_crossings = 0;
  int coincident_stretches = 0;
};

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

// The common frequencies of two curves and the difference of one property there.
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

// ---- Clustering ----

// Mean as first + mean deviation from it: exact when the members are equal (closed forms).
double mean_of(const std::vector<Crossing>& members, double Crossing::*field) {
  const double first = members.front().*field;
  double sum = 0;
  for (const auto& c : members)
    sum += c.*field - first;
  return first + sum / static_cast<double>(members.size());
}

FixedPoint summarise(std::vector<Crossing> members) {
  FixedPoint p;
  p.property = members.front().property;
  p.crossings = static_cast<int>(members.size());
  p.frequency_hz = mean_of(members, &Crossing::frequency_hz);
  p.value = mean_of(members, &Crossing::value);
  double spread2 = 0, f_var = 0, v_var = 0;
  for (const auto& c : members) {
    spread2 += (c.frequency_hz - p.frequency_hz) * (c.frequency_hz - p.frequency_hz);
    f_var += c.frequency_uncertainty_hz * c.frequency_uncertainty_hz;
    v_var += c.value_uncertainty * c.value_uncertainty;
  }
  const double n = static_cast<double>(members.size());
  // The spread describes the set of crossings (population SD); the centre's uncertainty treats
  // the members' noise as independent (pairs share curves, so it is a lower bound).
  p.spread_hz = std::sqrt(spread2 / n);
  p.frequency_uncertainty_hz = std::sqrt(f_var) / n;
  p.value_uncertainty = std::sqrt(v_var) / n;
  p.members = std::move(members);
  return p;
}

bool repeats_a_pair(std::span<const Crossing> members) {
  for (std::size_t i = 0; i < members.size(); ++i) {
    for (std::size_t j = i + 1; j < members.size(); ++j) {
      if (members[i].amplitude_a_m == members[j].amplitude_a_m &&
          members[i].amplitude_b_m == members[j].amplitude_b_m) {
        return true;
      }
    }
  }
  return false;
}

// Splits a frequency-sorted run at its widest gap until no part holds one pair twice.
void split_repeated_pairs(std::vector<Crossing> run, std::vector<std::vector<Crossing>>& out) {
  if (run.size() < 2 || !repeats_a_pair(run)) {
    out.push_back(std::move(run));
    return;
  }
  std::size_t cut = 1;
  double widest = -1;
  for (std::size_t i = 1; i < run.size(); ++i) {
    const double gap = run[i].frequency_hz - run[i - 1].frequency_hz;
    if (gap > widest) {
      widest = gap;
      cut = i;
    }
  }
  std::vector<Crossing> right(run.begin() + static_cast<std::ptrdiff_t>(cut), run.end());
  run.resize(cut);
  split_repeated_pairs(std::move(run), out);
  split_repeated_pairs(std::move(right), out);
}

std::vector<FixedPoint> cluster(std::vector<Crossing> crossings, double gap_rel) {
  std::sort(crossings.begin(), crossings.end(),
            [](const Crossing& a, const Crossing& b) { return a.frequency_hz < b.frequency_hz; });
  std::vector<std::vector<Crossing>> groups;
  std::vector<Crossing> run;
  for (const auto& c : crossings) {
    if (!run.empty()) {
      const double f0 = run.back().frequency_hz;
      if (c.frequency_hz - f0 > gap_rel * 0.5 * (f0 + c.frequency_hz)) {
        split_repeated_pairs(std::move(run), groups);
        run.clear();
      }
    }
    run.push_back(c);
  }
  if (!run.empty()) split_repeated_pairs(std::move(run), groups);
  std::vector<FixedPoint> points;
  for (auto& g : groups)
    points.push_back(summarise(std::move(g)));
  // Strongest first (most crossings), then by frequency: points[0] is the fixed point a reader
  // wants, a lone crossing of one noisy pair comes last.
  std::stable_sort(points.begin(), points.end(), [](const FixedPoint& a, const FixedPoint& b) {
    return a.crossings > b.crossings;
  });
  return points;
}

// The report's list for a property, const or not.
template <typename Report>
auto& slot(Report& report, Property property) {
  switch (property) {
    case Property::modulus:
      return report.P;
    case Property::inphase:
      return report.Q;
    case Property::loss_angle:
      return report.R;
    case Property::quadrature:
      return report.S;
    case Property::damping:
      return report.T;
  }
  return report.Q;
}

void check_options(const FixedPointOptions& o) {
  if (!(o.significance_sigma >= 0) || !std::isfinite(o.significance_sigma)) {
    throw InvalidInput("fixed points: significance_sigma must be finite and non-negative");
  }
  if (o.max_coincident_points < 0 || o.min_points_per_side < 1 ||
      !(o.max_frequency_uncertainty_per_step > 0)) {
    throw InvalidInput(
        "fixed points: max_coincident_points must be non-negative, min_points_per_side and "
        "max_frequency_uncertainty_per_step positive");
  }
  if (o.fit_points_per_side < 1 || o.fit_degree < 1) {
    throw InvalidInput("fixed points: fit_points_per_side and fit_degree must be at least 1");
  }
  if (!(o.same_value_rel >= 0) || !(o.cluster_gap_rel > 0) || !(o.model_grid_step_hz > 0)) {
    throw InvalidInput(
        "fixed points: same_value_rel must be non-negative, cluster_gap_rel and "
        "model_grid_step_hz positive");
  }
}

std::string format_short(double v) {
  std::ostringstream s;
  s.precision(4);
  s << v;
  return s.str();
}

std::string amplitudes_text(std::span<const double> amplitudes_m) {
  std::string text;
  for (const double a : amplitudes_m)
    text += (text.empty() ? "" : ", ") + format_short(units::m_to_mm(a));
  return text + " mm";
}

// "P 1 (6 crossings), Q 1 (6), ..." for the message.
std::string counts_text(const FixedPointReport& report) {
  std::string text;
  for (const Property property : kProperties) {
    const auto& points = report.of(property);
    int crossings = 0;
    for (const auto& p : points)
      crossings += p.crossings;
    // Appended piece by piece: GCC 12 warns (-Wrestrict, falsely) on long chains of +.
    std::ostringstream part;
    part << (text.empty() ? "" : "; ") << fixed_point_label(property) << " (" << to_string(property)
         << "): " << points.size() << (points.size() == 1 ? " point" : " points") << " from "
         << crossings << (crossings == 1 ? " crossing" : " crossings");
    if (!points.empty()) {
      part << " at";
      for (const auto& p : points)
        part << ' ' << format_short(p.frequency_hz);
      part << " Hz";
    }
    text += part.str();
  }
  return text;
}

}  // namespace

// ---- Names ----

std::string_view to_string(Property property) {
  switch (property) {
    case Property::modulus:
      return "K";
    case Property::inphase:
      return "k";
    case Property::quadrature:
      return "k2";
    case Property::loss_angle:
      return "phi";
    case Property::damping:
      return "b";
  }
  return "?";
}

Property property_from_string(std::string_view name) {
  for (const Property p : kProperties) {
    if (to_string(p) == name) return p;
  }
  throw InvalidInput("unknown property '" + std::string(name) + "' (K, k, k2, phi or b)");
}

char fixed_point_label(Property property) {
  switch (property) {
    case Property::modulus:
      return 'P';
    case Property::inphase:
      return 'Q';
    case Property::loss_angle:
      return 'R';
    case Property::quadrature:
      return 'S';
    case Property::damping:
      return 'T';
  }
  return '?';
}

double property_value(Property property, std::complex<double> K, double frequency_hz) {
  switch (property) {
    case Property::modulus:
      return std::abs(K);
    case Property::inphase:
      return K.real();
    case Property::quadrature:
      return K.imag();
    case Property::loss_angle:
      return std::arg(K);
    case Property::damping:
      return K.imag() / units::hz_to_rad_per_s(frequency_hz);  // b = k' / w (Eq. 1)
  }
  return kNaN;
}

const std::vector<FixedPoint>& FixedPointReport::of(Property property) const {
  return slot(*this, property);
}

// ---- Measured curves ----

FixedPointReport find_fixed_points(std::span<const FrfPoint> points,
                                   const FixedPointOptions& options) {
  check_options(options);
  for (std::size_t i = 0; i < points.size(); ++i)
    check_point(points[i], i);
  FixedPointReport report;
  const auto curves = group_into_curves(points, options.same_value_rel);
  for (const auto& c : curves)
    report.amplitudes_m.push_back(c.amplitude_m);
  if (!points.empty()) {
    const auto [lo, hi] = std::minmax_element(
        points.begin(), points.end(),
        [](const FrfPoint& a, const FrfPoint& b) { return a.frequency_hz < b.frequency_hz; });
    report.lo_hz = lo->frequency_hz;
    report.hi_hz = hi->frequency_hz;
  }
  if (curves.size() < 2) {
    report.message =
        points.empty()
            ? "no points: fixed points need curves of at least two amplitudes"
            : "one amplitude only (" + amplitudes_text(report.amplitudes_m) +
                  "): fixed points are crossings of the curves of different amplitudes, so "
                  "there are none to find; measure at least two amplitudes";
    return report;
  }
  int pairs_without_common = 0;
  bool all_stated = true;
  for (std::size_t i = 0; i < curves.size(); ++i) {
    all_stated = all_stated && !curves[i].k_sigma.empty();
    for (std::size_t j = i + 1; j < curves.size(); ++j) {
      bool common = true;
      for (const Property property : kProperties) {
        const auto series = pair_series(curves[i], curves[j], property, options.same_value_rel);
        common = series.frequency_hz.size() >= 2;
        auto found = crossings_of_series(series, property, curves[i], curves[j], options);
        report.coincident_stretches += found.coincident_stretches;
        report.shallow_crossings += found.shallow_crossings;
        report.crossings.insert(report.crossings.end(), found.crossings.begin(),
                                found.crossings.end());
      }
      if (!common) ++pairs_without_common;
    }
  }
  for (const Property property : kProperties) {
    std::vector<Crossing> of_property;
    for (const auto& c : report.crossings) {
      if (c.property == property) of_property.push_back(c);
    }
    slot(report, property) = cluster(std::move(of_property), options.cluster_gap_rel);
  }
  const std::size_t pairs = curves.size() * (curves.size() - 1) / 2;
  std::string message = std::to_string(curves.size()) + " amplitudes (" +
                        amplitudes_text(report.amplitudes_m) + "), " + std::to_string(pairs) +
                        " pairs of curves over " + format_short(report.lo_hz) + "-" +
                        format_short(report.hi_hz) + " Hz; " + counts_text(report) + ". ";
  if (report.coincident_stretches > 0) {
    message += std::to_string(report.coincident_stretches) +
               " change(s) of sign through more than " +
               std::to_string(options.max_coincident_points) +
               " points where two curves coincide within " +
               format_short(options.significance_sigma) + " sigma were not counted as crossings. ";
  }
  if (report.shallow_crossings > 0) {
    message += std::to_string(report.shallow_crossings) +
               " crossing(s) too shallow to place (frequency uncertainty over " +
               format_short(options.max_frequency_uncertainty_per_step) +
               " of the grid step: the curves run within noise of each other) were left out. ";
  }
  if (pairs_without_common > 0) {
    message += std::to_string(pairs_without_common) +
               " pair(s) of curves share fewer than two frequencies and were not compared. ";
  }
  message += all_stated ? "Uncertainties from the points' k and k' uncertainties."
                        : "Uncertainties from the scatter of local fits (the points state no "
                          "k and k' uncertainties).";
  report.message = std::move(message);
  return report;
}

// ---- The model's fixed points ----

FixedPointReport predicted_fixed_points(const MountParams& params,
                                        std::span<const double> amplitudes_m, double lo_hz,
                                        double hi_hz, const FixedPointOptions& options) {
  check_options(options);
  if (!(lo_hz > 0) || !(hi_hz > lo_hz) || !std::isfinite(hi_hz)) {
    throw InvalidInput("predicted fixed points: the band must satisfy 0 < lo < hi, got " +
                       std::to_string(lo_hz) + " to " + std::to_string(hi_hz) + " Hz");
  }
  for (const double a : amplitudes_m) {
    if (!(a > 0) || !std::isfinite(a)) {
      throw InvalidInput("predicted fixed points: amplitudes must be positive and finite, got " +
                         std::to_string(a) + " m");
    }
  }
  const EquivalentLinearModel model(params);  // throws InvalidInput for nonlinear effects
  FixedPointReport report;
  report.lo_hz = lo_hz;
  report.hi_hz = hi_hz;
  report.amplitudes_m.assign(amplitudes_m.begin(), amplitudes_m.end());
  std::sort(report.amplitudes_m.begin(), report.amplitudes_m.end());
  report.amplitudes_m.erase(
      std::unique(report.amplitudes_m.begin(), report.amplitudes_m.end(),
                  [&](double a, double b) { return same(a, b, options.same_value_rel); }),
      report.amplitudes_m.end());
  const auto& amps = report.amplitudes_m;
  if (amps.size() < 2) {
    report.message =
        "fewer than two distinct amplitudes: the model's curves have no crossings to predict";
    return report;
  }

  // The closed forms hold for the paper's model with the effects that only change its
  // parameters (folded into Kl and mr); frequency-dependent effects move the invariants.
  const TermContributions terms = contributions(params.effects);
  const bool closed_forms_hold = terms.only_paper_parameters();
  const double mr_total = params.mr_kg + terms.mass_kg;
  const bool p_closed_form = closed_forms_hold && params.br_ns_per_m == 0 && mr_total == 0;

  // Curves on a uniform grid; each change of sign refined on the model itself.
  const auto steps =
      static_cast<std::size_t>(std::ceil((hi_hz - lo_hz) / options.model_grid_step_hz));
  std::vector<double> grid(steps + 1);
  for (std::size_t i = 0; i <= steps; ++i)
    grid[i] = i == steps
                  ? hi_hz
                  : lo_hz + (hi_hz - lo_hz) * static_cast<double>(i) / static_cast<double>(steps);
  std::vector<std::vector<std::complex<double>>> curves(amps.size());
  for (std::size_t a = 0; a < amps.size(); ++a) {
    for (const double f : grid)
      curves[a].push_back(model.stiffness(f, amps[a]));
  }
  const auto q = q_point(params);
  const auto p = p_point(params);
  for (const Property property : kProperties) {
    const bool from_closed_form = (property == Property::inphase && closed_forms_hold) ||
                                  (property == Property::modulus && p_closed_form);
    for (std::size_t a = 0; a < amps.size(); ++a) {
      for (std::size_t b = a + 1; b < amps.size(); ++b) {
        if (from_closed_form) {
          const auto& at = property == Property::inphase ? q : p;
          if (at.frequency_hz < lo_hz || at.frequency_hz > hi_hz) continue;
          Crossing c;
          c.property = property;
          c.amplitude_a_m = amps[a];
          c.amplitude_b_m = amps[b];
          c.frequency_hz = at.frequency_hz;
          c.value = at.value;
          report.crossings.push_back(c);
          continue;
        }
        const auto difference = [&](double f) {
          return property_difference(property, model.stiffness(f, amps[a]),
                                     model.stiffness(f, amps[b]), f);
        };
        // Roundoff level of the difference: below it the curves are the same.
        double scale = 0;
        for (std::size_t i = 0; i < grid.size(); ++i)
          scale = std::max(scale, std::abs(property_value(property, curves[a][i], grid[i])));
        const double floor = 1e-12 * scale;
        std::optional<std::size_t> previous;
        for (std::size_t i = 0; i < grid.size(); ++i) {
          const double d = property_difference(property, curves[a][i], curves[b][i], grid[i]);
          if (std::abs(d) <= floor) continue;
          if (previous) {
            const double d_prev = property_difference(property, curves[a][*previous],
                                                      curves[b][*previous], grid[*previous]);
            if ((d > 0) != (d_prev > 0)) {
              Crossing c;
              c.property = property;
              c.amplitude_a_m = amps[a];
              c.amplitude_b_m = amps[b];
              c.frequency_hz = bracketed_root(difference, grid[*previous], grid[i]);
              const auto Ka = model.stiffness(c.frequency_hz, amps[a]);
              const auto Kb = model.stiffness(c.frequency_hz, amps[b]);
              c.value = property_value(property, Kb, c.frequency_hz) +
                        0.5 * property_difference(property, Ka, Kb, c.frequency_hz);
              const double h = 1e-6 * c.frequency_hz;
              c.slope_difference_per_hz =
                  (difference(c.frequency_hz + h) - difference(c.frequency_hz - h)) / (2 * h);
              report.crossings.push_back(c);
            }
          }
          previous = i;
        }
      }
    }
    std::vector<Crossing> of_property;
    for (const auto& c : report.crossings) {
      if (c.property == property) of_property.push_back(c);
    }
    auto clusters = cluster(std::move(of_property), options.cluster_gap_rel);
    if (from_closed_form) {
      for (auto& fp : clusters)
        fp.closed_form = true;
    }
    slot(report, property) = std::move(clusters);
  }

  std::string message = "the equivalent-linear model at " + std::to_string(amps.size()) +
                        " amplitudes (" + amplitudes_text(amps) + ") over " + format_short(lo_hz) +
                        "-" + format_short(hi_hz) + " Hz: " + counts_text(report) + ". ";
  if (closed_forms_hold) {
    message += "Q from its closed form (f = fn, k = kr + Ap^2 Ku), the same for every pair. ";
    if (q.frequency_hz < lo_hz || q.frequency_hz > hi_hz) {
      message += "fn = " + format_short(q.frequency_hz) + " Hz is outside the band. ";
    }
  } else {
    message += "Q found numerically: frequency-dependent effects make the closed form inexact. ";
  }
  if (p_closed_form) {
    message += "P from its closed form (exact for br = 0). ";
  } else {
    message +=
        "P found numerically per pair: its closed form is exact only for br = 0 and "
        "mr = 0 (it would put P at " +
        format_short(p.frequency_hz) + " Hz), so P drifts a little with the pair. ";
  }
  message +=
      "R, S and T are crossings of the model's curves per pair: their spread is the "
      "model's, not noise.";
  report.message = std::move(message);
  return report;
}

}  // namespace hem
