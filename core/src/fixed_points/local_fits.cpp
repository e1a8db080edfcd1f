// Local fits near a crossing: a weighted polynomial of a series, a rational function of a curve.
#include "fixed_point_stages.hpp"

#include "hem/support/units.hpp"

namespace hem::fixed_point_stages {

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

std::pair<std::size_t, std::size_t> curve_window(const Curve& curve, double f_lo, double f_hi) {
  const auto& f = curve.frequency_hz;
  const auto lo = static_cast<std::size_t>(std::lower_bound(f.begin(), f.end(), f_lo) - f.begin());
  const auto hi = static_cast<std::size_t>(std::upper_bound(f.begin(), f.end(), f_hi) - f.begin());
  return {lo, hi};
}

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

}  // namespace hem::fixed_point_stages
