#include "hem/measurement/signal.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <numeric>
#include <sstream>

#include "hem/io/frf_csv.hpp"
#include "hem/measurement/dynamic_properties.hpp"
#include "hem/support/error.hpp"
#include "hem/support/units.hpp"

namespace hem {

std::string_view to_string(FundamentalMethod method) {
  switch (method) {
    case FundamentalMethod::kSingleBinDft:
      return "single-bin DFT";
    case FundamentalMethod::kLeastSquares:
      return "least squares";
  }
  return "unknown";
}

namespace {

using Cov2 = std::array<std::array<double, 2>, 2>;  // covariance of (Re X, Im X)

// What the fit of one channel gives.
struct ChannelFit {
  double mean = 0;
  std::vector<std::complex<double>> harmonics;  // X_1..X_H
  Cov2 fundamental_covariance{};                // of (Re X_1, Im X_1)
  double noise_rms = 0;                         // sqrt(RSS / degrees of freedom)
  double half_mean_difference = 0;              // mean of last half - first half of the residual
  double half_mean_standard_error = 0;          // of that difference, for white noise
};

std::string describe(const DwellSignals& dwell) {
  std::ostringstream text;
  text << "dwell at " << units::m_to_mm(dwell.amplitude_m) << " mm, " << dwell.frequency_hz
       << " Hz";
  if (dwell.first_line > 0) text << " (line " << dwell.first_line << ")";
  return text.str();
}

[[noreturn]] void reject(const DwellSignals& dwell, const std::string& why) {
  throw InvalidInput(describe(dwell) + ": " + why);
}

void validate(const DwellSignals& dwell) {
  if (!std::isfinite(dwell.frequency_hz) || dwell.frequency_hz <= 0)
    reject(dwell, "frequency must be positive and finite");
  if (!std::isfinite(dwell.amplitude_m) || dwell.amplitude_m <= 0)
    reject(dwell, "commanded amplitude must be positive and finite");
  const std::size_t n = dwell.time_s.size();
  if (dwell.displacement_m.size() != n || dwell.force_n.size() != n) {
    reject(dwell, "time, displacement and force have different lengths (" + std::to_string(n) +
                      ", " + std::to_string(dwell.displacement_m.size()) + ", " +
                      std::to_string(dwell.force_n.size()) + ")");
  }
  if (n < 2) reject(dwell, "fewer than 2 periods (" + std::to_string(n) + " samples)");
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(dwell.time_s[i]) || !std::isfinite(dwell.displacement_m[i]) ||
        !std::isfinite(dwell.force_n[i])) {
      reject(dwell, "non-finite sample at row " + std::to_string(i + 1) + " of the dwell");
    }
    if (i > 0 && !(dwell.time_s[i] > dwell.time_s[i - 1]))
      reject(dwell, "time does not increase at row " + std::to_string(i + 1) + " of the dwell");
  }
}

// Longest run of consecutive samples exactly equal to the channel's maximum or minimum: a
// saturated channel sits at its rail for several samples.
std::size_t longest_extreme_run(std::span<const double> x) {
  const auto [lo, hi] = std::minmax_element(x.begin(), x.end());
  const double min = *lo, max = *hi;
  std::size_t longest = 0, at_max = 0, at_min = 0;
  for (const double v : x) {
    at_max = v == max ? at_max + 1 : 0;
    at_min = v == min ? at_min + 1 : 0;
    longest = std::max({longest, at_max, at_min});
  }
  return longest;
}

double largest_magnitude(std::span<const double> x) {
  double largest = 0;
  for (const double v : x)
    largest = std::max(largest, std::abs(v));
  return largest;
}

// Residual statistics shared by both paths.
void finish_residual(ChannelFit& fit, std::span<const double> residual, std::size_t first_half,
                     std::size_t parameters) {
  const std::size_t n = residual.size();
  double rss = 0, sum_first = 0, sum_last = 0;
  for (std::size_t i = 0; i < n; ++i) {
    rss += residual[i] * residual[i];
    (i < first_half ? sum_first : sum_last) += residual[i];
  }
  fit.noise_rms = std::sqrt(rss / static_cast<double>(n - parameters));
  const auto n1 = static_cast<double>(first_half), n2 = static_cast<double>(n - first_half);
  fit.half_mean_difference = sum_last / n2 - sum_first / n1;
  fit.half_mean_standard_error = fit.noise_rms * std::sqrt(1.0 / n1 + 1.0 / n2);
}

// Single-bin DFT of harmonics 1..H over n samples spanning `periods` whole periods. The bins h *
// periods are exact DFT bins, so offset and harmonics are orthogonal and the projection is the
// least-squares fit. The phase index h * periods * i (mod n) is always a multiple of g =
// gcd(periods, n), so the twiddles are the n / g roots of unity (32 for the rig's plan).
class WholePeriodDft {
 public:
  WholePeriodDft(std::size_t n, std::size_t periods, int harmonics) : n_(n), harmonics_(harmonics) {
    const std::size_t g = std::gcd(periods, n);
    roots_ = n / g;
    periods_ = periods / g;
    twiddle_.resize(roots_);
    const double step = 2.0 * std::numbers::pi / static_cast<double>(roots_);
    for (std::size_t m = 0; m < roots_; ++m)
      twiddle_[m] = std::polar(1.0, -step * static_cast<double>(m));
  }

  ChannelFit fit(std::span<const double> x, std::vector<double>& residual) const {
    ChannelFit result;
    const auto n = static_cast<double>(n_);
    // Every sample sits on one of the `roots` phases: fold the window onto them first, so the
    // harmonics cost roots, not n, operations each (same sums, another order).
    std::vector<double> folded(roots_, 0.0);
    for (std::size_t i = 0, m = 0; i < n_; ++i) {
      folded[m] += x[i];
      m += periods_;
      if (m >= roots_) m -= roots_;
    }
    double sum = 0;
    for (const double v : folded)
      sum += v;
    result.mean = sum / n;
    result.harmonics.resize(static_cast<std::size_t>(harmonics_));
    std::vector<double> model(roots_, result.mean);  // offset + harmonics at each phase
    for (int h = 1; h <= harmonics_; ++h) {
      // h < roots / 2 (Nyquist cap), so one subtraction keeps the index in range.
      const auto stride = static_cast<std::size_t>(h);
      std::complex<double> acc = 0;
      for (std::size_t m = 0, k = 0; m < roots_; ++m) {
        acc += folded[m] * twiddle_[k];
        k += stride;
        if (k >= roots_) k -= roots_;
      }
      const std::complex<double> amplitude = acc * (2.0 / n);
      result.harmonics[static_cast<std::size_t>(h - 1)] = amplitude;
      // Re(X e^{j theta}) = Re X cos theta - Im X sin theta, and twiddle = cos - j sin.
      for (std::size_t m = 0, k = 0; m < roots_; ++m) {
        model[m] += amplitude.real() * twiddle_[k].real() + amplitude.imag() * twiddle_[k].imag();
        k += stride;
        if (k >= roots_) k -= roots_;
      }
    }
    residual.resize(n_);
    for (std::size_t i = 0, m = 0; i < n_; ++i) {
      residual[i] = x[i] - model[m];
      m += periods_;
      if (m >= roots_) m -= roots_;
    }
    finish_residual(result, residual, n_ / 2, 1 + 2 * static_cast<std::size_t>(harmonics_));
    // White noise of variance s^2: Var Re X = (4 / n^2) s^2 sum cos^2 = 2 s^2 / n, likewise Im,
    // uncorrelated.
    const double variance = 2.0 * result.noise_rms * result.noise_rms / n;
    result.fundamental_covariance = {{{variance, 0.0}, {0.0, variance}}};
    return result;
  }

 private:
  std::size_t n_;
  int harmonics_;
  std::size_t roots_ = 0;    // n / g
  std::size_t periods_ = 0;  // periods / g
  std::vector<std::complex<double>> twiddle_;
};

// Both channels by one least-squares fit of offset (+ drift) + harmonics 1..H at the commanded
// frequency, over all samples (any sampling, any span).
std::array<ChannelFit, 2> least_squares_fit(const DwellSignals& dwell, int harmonics,
                                            bool fit_drift) {
  const std::span<const double> t = dwell.time_s;
  const auto n = static_cast<Eigen::Index>(t.size());
  const Eigen::Index drift_columns = fit_drift ? 1 : 0;
  const Eigen::Index first_harmonic = 1 + drift_columns;
  const Eigen::Index p = first_harmonic + 2 * harmonics;
  const double omega = units::hz_to_rad_per_s(dwell.frequency_hz);
  const double t0 = t.front();
  const double t_mid = 0.5 * (t.front() + t.back());
  const double half_span = 0.5 * (t.back() - t.front());

  Eigen::MatrixXd a(n, p);
  Eigen::MatrixXd b(n, 2);
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto ti = t[static_cast<std::size_t>(i)];
    a(i, 0) = 1.0;
    if (fit_drift) a(i, 1) = (ti - t_mid) / half_span;  // scaled to [-1, 1]
    const std::complex<double> z = std::polar(1.0, omega * (ti - t0));
    std::complex<double> zh = z;
    for (int h = 1; h <= harmonics; ++h) {
      a(i, first_harmonic + 2 * (h - 1)) = zh.real();
      a(i, first_harmonic + 2 * (h - 1) + 1) = zh.imag();
      zh *= z;
    }
    b(i, 0) = dwell.force_n[static_cast<std::size_t>(i)];
    b(i, 1) = dwell.displacement_m[static_cast<std::size_t>(i)];
  }
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(a);
  const Eigen::MatrixXd beta = qr.solve(b);
  Eigen::MatrixXd residual = b - a * beta;
  // A = Q R, so (A^T A)^-1 = R^-1 R^-T.
  const Eigen::MatrixXd r_inverse =
      qr.matrixQR().topLeftCorner(p, p).triangularView<Eigen::Upper>().solve(
          Eigen::MatrixXd::Identity(p, p));
  const Eigen::Matrix2d unit_covariance = (r_inverse.middleRows(first_harmonic, 2) *
                                           r_inverse.middleRows(first_harmonic, 2).transpose());

  // The drift test asks about the mean, so a fitted drift is put back into the residual.
  if (fit_drift) residual += a.col(1) * beta.row(1);
  std::size_t first_half = 0;
  while (first_half < t.size() && t[first_half] < t_mid)
    ++first_half;

  std::array<ChannelFit, 2> fits;
  std::vector<double> column(t.size());
  for (Eigen::Index c = 0; c < 2; ++c) {
    ChannelFit& fit = fits[static_cast<std::size_t>(c)];
    fit.mean = beta(0, c);
    fit.harmonics.resize(static_cast<std::size_t>(harmonics));
    // x = c cos + s sin = Re((c - j s) e^{j theta}).
    for (int h = 1; h <= harmonics; ++h) {
      fit.harmonics[static_cast<std::size_t>(h - 1)] = {beta(first_harmonic + 2 * (h - 1), c),
                                                        -beta(first_harmonic + 2 * (h - 1) + 1, c)};
    }
    for (std::size_t i = 0; i < t.size(); ++i)
      column[i] = residual(static_cast<Eigen::Index>(i), c);
    finish_residual(fit, column, std::clamp<std::size_t>(first_half, 1, t.size() - 1),
                    static_cast<std::size_t>(p));
    const double s2 = fit.noise_rms * fit.noise_rms;
    // (Re X, Im X) = (c, -s): the cross term changes sign.
    fit.fundamental_covariance = {{{s2 * unit_covariance(0, 0), -s2 * unit_covariance(0, 1)},
                                   {-s2 * unit_covariance(1, 0), s2 * unit_covariance(1, 1)}}};
  }
  return fits;
}

// J C J^T for J the real 2x2 matrix of multiplication by the complex number a.
Cov2 propagate(std::complex<double> a, const Cov2& c) {
  const double j[2][2] = {{a.real(), -a.imag()}, {a.imag(), a.real()}};
  Cov2 out{};
  for (int r = 0; r < 2; ++r)
    for (int s = 0; s < 2; ++s)
      for (int u = 0; u < 2; ++u)
        for (int v = 0; v < 2; ++v)
          out[r][s] += j[r][u] * c[u][v] * j[s][v];
  return out;
}

bool drifts(const ChannelFit& fit, const DwellEstimationOptions& options) {
  const double difference = std::abs(fit.half_mean_difference);
  return difference > options.drift_threshold_sigma * fit.half_mean_standard_error &&
         difference > options.drift_min_relative * std::abs(fit.harmonics.front());
}

}  // namespace

DwellEstimate estimate_dwell(const DwellSignals& dwell, const DwellEstimationOptions& options) {
  validate(dwell);
  const std::span<const double> t = dwell.time_s;
  const std::size_t n_total = t.size();
  const double mean_step = (t.back() - t.front()) / static_cast<double>(n_total - 1);
  double worst_step_error = 0;
  for (std::size_t i = 1; i < n_total; ++i)
    worst_step_error = std::max(worst_step_error, std::abs(t[i] - t[i - 1] - mean_step));
  const bool uniform = worst_step_error <= options.uniform_step_tolerance * mean_step;

  const double samples_per_period = 1.0 / (dwell.frequency_hz * mean_step);
  if (!(samples_per_period > 2.0)) {
    reject(dwell, "sampled at " + std::to_string(samples_per_period) +
                      " samples per period; more than 2 are needed (Nyquist)");
  }
  const double tolerance = options.whole_period_tolerance_samples;
  // Each sample stands for one step of time (rectangle rule), so n samples span n steps.
  const double periods_total = static_cast<double>(n_total) / samples_per_period;
  // Written so that an infinite samples_per_period (a step of 0 after rounding) is rejected too.
  if (!(periods_total >= 2.0 - tolerance / samples_per_period)) {
    reject(dwell, "fewer than 2 periods (" + std::to_string(periods_total) + ")");
  }
  const auto near_integer_samples = [&](double periods) {
    return std::abs(periods - std::round(periods)) * samples_per_period <= tolerance;
  };
  // Whole periods with or without a duplicated end point.
  const bool whole_periods = near_integer_samples(periods_total) ||
                             near_integer_samples(periods_total - 1.0 / samples_per_period);

  // Largest whole number of periods, and whether that window is a whole number of samples.
  const auto window_periods =
      static_cast<std::size_t>(std::floor(periods_total + tolerance / samples_per_period));
  const double window_samples = static_cast<double>(window_periods) * samples_per_period;
  const auto window_n = static_cast<std::size_t>(std::llround(window_samples));
  const bool dft = !options.force_least_squares && uniform && window_periods >= 2 &&
                   std::abs(window_samples - static_cast<double>(window_n)) <= tolerance &&
                   window_n <= n_total;

  // Harmonics below Nyquist: h < samples_per_period / 2.
  const int nyquist_cap = static_cast<int>(std::ceil(samples_per_period / 2.0)) - 1;
  const int harmonics = std::clamp(options.harmonics, 1, std::max(1, nyquist_cap));

  DwellEstimate estimate;
  std::array<ChannelFit, 2> fits;  // force, displacement
  DwellEstimationSummary& summary = estimate.summary;
  summary.harmonics = harmonics;
  summary.samples_per_period = samples_per_period;
  double n_periods = 0;
  if (dft) {
    const WholePeriodDft transform(window_n, window_periods, harmonics);
    std::vector<double> residual;
    fits[0] = transform.fit(dwell.force_n, residual);
    fits[1] = transform.fit(dwell.displacement_m, residual);
    summary.method = FundamentalMethod::kSingleBinDft;
    summary.samples_used = window_n;
    summary.samples_dropped = n_total - window_n;
    n_periods = static_cast<double>(window_periods);
  } else {
    fits = least_squares_fit(dwell, harmonics, options.fit_linear_drift);
    summary.method = FundamentalMethod::kLeastSquares;
    summary.samples_used = n_total;
    n_periods = periods_total;
  }
  const ChannelFit& force = fits[0];
  const ChannelFit& displacement = fits[1];

  const std::complex<double> f1 = force.harmonics.front();
  const std::complex<double> y1 = displacement.harmonics.front();
  // Relative to the channel's own size: a constant displacement leaves a round-off residue of
  // 1e-16 of its level in the bin, which is no motion at the frequency either (K* would be the
  // force over that residue).
  if (!(std::abs(y1) > 1e-9 * largest_magnitude(dwell.displacement_m))) {
    reject(dwell, "the displacement has no component at the frequency");
  }
  // A force without a fundamental (a load cell that reads zero) has no THD to report and makes
  // K* = 0, which no mount has: the dwell is not a measurement.
  if (!(std::abs(f1) > 1e-9 * largest_magnitude(dwell.force_n))) {
    reject(dwell, "the force has no component at the frequency");
  }
  const std::complex<double> stiffness = f1 / y1;
  if (!std::isfinite(stiffness.real()) || !std::isfinite(stiffness.imag()))
    reject(dwell, "the displacement amplitude is too small for a finite stiffness");

  // dK = dF / Y1 - K dY / Y1 (first order), force and displacement noise independent.
  const Cov2 from_force = propagate(1.0 / y1, force.fundamental_covariance);
  const Cov2 from_displacement = propagate(-stiffness / y1, displacement.fundamental_covariance);

  FrfPoint& point = estimate.point;
  point.amplitude_m = dwell.amplitude_m;
  point.frequency_hz = dwell.frequency_hz;
  point.stiffness_n_per_m = stiffness;
  point.k_uncertainty_n_per_m = std::sqrt(from_force[0][0] + from_displacement[0][0]);
  point.k2_uncertainty_n_per_m = std::sqrt(from_force[1][1] + from_displacement[1][1]);
  point.n_periods = n_periods;
  double distortion_power = 0;
  for (std::size_t h = 1; h < force.harmonics.size(); ++h)
    distortion_power += std::norm(force.harmonics[h]);
  point.thd = std::sqrt(distortion_power) / std::abs(f1);
  // Finite samples can still overflow or underflow on the way (squares of 1e200, a stiffness of
  // 1e303 times its variance): the dwell is refused rather than written as inf or NaN.
  const auto require_finite = [&](double value, const char* what) {
    if (!std::isfinite(value)) {
      reject(dwell, std::string(what) + " is not a finite number (" + format_number(value) +
                        "): the force or displacement samples are outside the range the "
                        "estimate can compute (|F1| = " +
                        format_number(std::abs(f1)) + " N, |Y1| = " + format_number(std::abs(y1)) +
                        " m)");
    }
  };
  require_finite(*point.k_uncertainty_n_per_m, "the uncertainty of k");
  require_finite(*point.k2_uncertainty_n_per_m, "the uncertainty of k'");
  if (point.thd) require_finite(*point.thd, "the force's THD");

  const auto flag = [&](std::string_view name) { point.flags.emplace_back(name); };
  if (!whole_periods) flag(dwell_flags::kNotWholePeriods);
  if (!uniform) flag(dwell_flags::kUnevenSampling);
  if (longest_extreme_run(dwell.force_n) >= options.clipping_run_samples ||
      longest_extreme_run(dwell.displacement_m) >= options.clipping_run_samples) {
    flag(dwell_flags::kClipping);
  }
  if (drifts(force, options) || drifts(displacement, options)) flag(dwell_flags::kDrift);
  if (n_periods < options.requested_periods - tolerance / samples_per_period)
    flag(dwell_flags::kFewPeriods);
  if (std::abs(std::abs(y1) - dwell.amplitude_m) > options.amplitude_tolerance * dwell.amplitude_m)
    flag(dwell_flags::kAmplitudeOff);
  if (point.thd && *point.thd > options.distortion_threshold) flag(dwell_flags::kHighDistortion);

  estimate.force_fundamental_n = f1;
  estimate.displacement_fundamental_m = y1;
  estimate.force_harmonics_n = force.harmonics;
  estimate.force_mean_n = force.mean;
  estimate.displacement_mean_m = displacement.mean;
  estimate.force_noise_rms_n = force.noise_rms;
  estimate.displacement_noise_rms_m = displacement.noise_rms;

  std::ostringstream message;
  message << to_string(summary.method) << " over ";
  if (dft) {
    message << window_periods << " whole periods (" << window_n << " samples";
    if (summary.samples_dropped > 0) message << ", " << summary.samples_dropped << " dropped";
    message << ")";
  } else {
    message << n_total << " samples (" << periods_total << " periods; "
            << (!uniform                      ? "uneven sampling"
                : options.force_least_squares ? "requested"
                                              : "whole periods are not whole samples")
            << ")";
  }
  message << ", " << harmonics << " harmonics; flags:";
  if (point.flags.empty()) message << " none";
  for (const auto& name : point.flags)
    message << " " << name;
  summary.message = message.str();
  return estimate;
}

std::vector<FrfPoint> estimate_frf(std::span<const DwellSignals> dwells,
                                   const DwellEstimationOptions& options) {
  std::vector<FrfPoint> points;
  points.reserve(dwells.size());
  for (const DwellSignals& dwell : dwells)
    points.push_back(estimate_dwell(dwell, options).point);
  return points;
}

}  // namespace hem
