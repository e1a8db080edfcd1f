// The stages of the fixed points, shared by their files (internal to hem_core): the curves of
// one amplitude, the local fits, the crossings of a pair of curves, their clustering, and the
// report's text.
#pragma once

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <cstddef>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "hem/fixed_points/fixed_points.hpp"

namespace hem::fixed_point_stages {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// ---- Curves (curves.cpp) ----

// One amplitude's points, sorted by frequency, duplicates of a frequency averaged.
struct Curve {
  double amplitude_m = 0;
  std::vector<double> frequency_hz;
  std::vector<std::complex<double>> stiffness;
  // Standard uncertainties of k and k' per point; empty when any point lacks them.
  std::vector<double> k_sigma, k2_sigma;
};

bool same(double a, double b, double rel);
// Throws InvalidInput naming the point (1-based) and what is wrong with it.
void check_point(const FrfPoint& p, std::size_t index);
// One curve per amplitude (amplitudes within `rel` are one), frequencies within `rel` averaged.
std::vector<Curve> group_into_curves(std::span<const FrfPoint> points, double rel);
// Standard uncertainty of a property from those of k and k', to first order.
double property_sigma(Property property, std::complex<double> K, double frequency_hz,
                      double k_sigma, double k2_sigma);
// value_a - value_b; the loss angle's difference is taken on the circle, arg(Ka / Kb).
double property_difference(Property property, std::complex<double> a, std::complex<double> b,
                           double frequency_hz);

// ---- Local fits (local_fits.cpp) ----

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
                             int degree);

// The noise of a series without stated uncertainties: the median over sliding windows of the
// scatter about a local cubic, corrected for the median of chi^2 (a robust pooled estimate:
// windows across a sharp resonance, where the cubic misfits, do not dominate it).
double scatter_sd(std::span<const double> x, std::span<const double> y, int degree);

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

// d property / d(Re K, Im K): first-order propagation from k and k' to the other properties.
std::array<double, 2> property_gradient(Property property, std::complex<double> K,
                                        double frequency_hz);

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
std::optional<RationalFit> fit_rational(const Curve& curve, std::size_t lo, std::size_t hi);

// Indices [lo, hi) of the points of `curve` within [f_lo, f_hi].
std::pair<std::size_t, std::size_t> curve_window(const Curve& curve, double f_lo, double f_hi);

// The crossing of one property of two local rational fits within [f_a, f_b], with its
// uncertainty from both fits' covariances; nullopt when the fits do not cross there.
std::optional<Crossing> rational_crossing(const RationalFit& fa, const RationalFit& fb,
                                          Property property, double f_a, double f_b);

// ---- Crossings of one pair of curves (crossings.cpp) ----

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

// The crossings of one property in a pair's series, from local rational fits of the two curves
// where they succeed, else from a local polynomial fit of the difference.
PairCrossings crossings_of_series(const PairSeries& s, Property property, const Curve& curve_a,
                                  const Curve& curve_b, const FixedPointOptions& options);

// The common frequencies of two curves and the difference of one property there.
PairSeries pair_series(const Curve& a, const Curve& b, Property property, double rel);

// ---- Clustering (clustering.cpp) ----

// Crossings within `gap_rel` of each other in frequency are one fixed point, a pair at most once.
std::vector<FixedPoint> cluster(std::vector<Crossing> crossings, double gap_rel);

// ---- The report (fixed_points.cpp) ----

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

// Throws InvalidInput for options out of their range.
void check_options(const FixedPointOptions& o);
// Throws TooCostly when `amplitudes` exceeds o.max_amplitudes (`what` begins the message).
void check_amplitude_count(std::size_t amplitudes, const FixedPointOptions& o,
                           std::string_view what);
std::string format_short(double v);
std::string amplitudes_text(std::span<const double> amplitudes_m);
// "P 1 (6 crossings), Q 1 (6), ..." for the message.
std::string counts_text(const FixedPointReport& report);

}  // namespace hem::fixed_point_stages
