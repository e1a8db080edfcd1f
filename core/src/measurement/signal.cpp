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
#include "hem/support/chi_square.hpp"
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

// A drive whose distortion above the noise (harmonics 2..kDriveHarmonics) exceeds this carries
// those harmonics in the point, for the model of the dwell (FrfPoint::drive_harmonics).
constexpr double kDriveHarmonicsThd = 1e-3;
constexpr std::size_t kDriveHarmonics = 5;

// What the fit of one channel gives.
struct ChannelFit {
  double mean = 0;
  std::vector<std::complex<double>> harmonics;  // X_1..X_H
  Cov2 fundamental_covariance{};                // of (Re X_1, Im X_1), white noise
  double noise_rms = 0;                         // sqrt(RSS / degrees of freedom)
  double drift = 0;                             // fitted change of the mean over the record
  double drift_standard_error = 0;              // of that change, for white noise
  // Power of the residual in the DFT bins around the fundamental's over white noise's (1 for
  // white noise), and its degrees of freedom (0: not estimated).
  double colour_ratio = 1;
  double colour_degrees_of_freedom = 0;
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

double residual_rms(std::span<const double> residual, std::size_t parameters) {
  double rss = 0;
  for (const double r : residual)
    rss += r * r;
  return std::sqrt(rss / static_cast<double>(residual.size() - parameters));
}

// The record's time scaled to [-1, 1] (first to last sample): the drift column of both paths.
double centred_time(double t, double t_mid, double half_span) {
  return (t - t_mid) / half_span;
}

// Single-bin DFT of harmonics 1..H over n samples spanning `periods` whole periods. The bins h *
// periods are exact DFT bins, so offset and harmonics are orthogonal and the projection is the
// least-squares fit. The phase index h * periods * i (mod n) is always a multiple of g =
// gcd(periods, n), so the twiddles are the n / g roots of unity (32 for the rig's plan).
//
// A linear drift of the mean is not orthogonal to the harmonics (a ramp over whole periods has
// a quadrature component at every harmonic: a force drifting 2 N over 32 periods moves F1 by
// 2 / (32 pi) N), so it is fitted with them: its coefficient is the residual's projection on
// the part of the ramp the harmonics do not explain, tau_perp.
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
    ramp_.resize(n_);
    const double mid = 0.5 * static_cast<double>(n_ - 1);
    for (std::size_t i = 0; i < n_; ++i)
      ramp_[i] = centred_time(static_cast<double>(i), mid, mid);
    ramp_fit_ = project(ramp_, ramp_perp_);
    for (const double r : ramp_perp_)
      ramp_perp_norm2_ += r * r;
  }

  ChannelFit fit(std::span<const double> x, bool remove_drift, std::size_t colour_bins_each_side,
                 std::vector<double>& residual) const {
    ChannelFit result = project(x, residual);
    double dot = 0;
    for (std::size_t i = 0; i < n_; ++i)
      dot += residual[i] * ramp_perp_[i];
    const double d = dot / ramp_perp_norm2_;  // per unit of centred time
    std::size_t parameters = 1 + 2 * static_cast<std::size_t>(harmonics_);
    if (remove_drift) {
      result.mean -= d * ramp_fit_.mean;
      for (std::size_t h = 0; h < result.harmonics.size(); ++h)
        result.harmonics[h] -= d * ramp_fit_.harmonics[h];
      for (std::size_t i = 0; i < n_; ++i)
        residual[i] -= d * ramp_perp_[i];
      ++parameters;
    }
    result.noise_rms = residual_rms(residual, parameters);
    result.drift = 2 * d;
    result.drift_standard_error = 2 * result.noise_rms / std::sqrt(ramp_perp_norm2_);
    // White noise of variance s^2: Var Re X = (4 / n^2) s^2 sum cos^2 = 2 s^2 / n, likewise Im,
    // uncorrelated; a removed drift adds Var d X_ramp X_ramp^T (d is independent of the plain
    // projection, tau_perp being orthogonal to the harmonics).
    const double s2 = result.noise_rms * result.noise_rms;
    const double variance = 2.0 * s2 / static_cast<double>(n_);
    result.fundamental_covariance = {{{variance, 0.0}, {0.0, variance}}};
    if (remove_drift) {
      const std::complex<double> r = ramp_fit_.harmonics.front();
      const double drift_variance = s2 / ramp_perp_norm2_;
      result.fundamental_covariance[0][0] += drift_variance * r.real() * r.real();
      result.fundamental_covariance[0][1] += drift_variance * r.real() * r.imag();
      result.fundamental_covariance[1][0] += drift_variance * r.real() * r.imag();
      result.fundamental_covariance[1][1] += drift_variance * r.imag() * r.imag();
    }
    // The noise's colour: the residual's power in the bins beside the fundamental's
    // (f (1 +- j / periods), harmonics' bins skipped) over white noise's 4 s^2 / n in each. Those
    // bins are as narrow as the fundamental's, so they see the noise that it does.
    const std::size_t periods = periods_ * (n_ / roots_);
    std::size_t bins = 0;
    double power = 0;
    for (std::size_t j = 1; j <= colour_bins_each_side; ++j) {
      for (const std::size_t k : {periods + j, periods - std::min(j, periods)}) {
        if (k == 0 || k % periods == 0 || 2 * k >= n_) continue;
        const std::complex<double> step = std::polar(
            1.0, -2.0 * std::numbers::pi * static_cast<double>(k) / static_cast<double>(n_));
        std::complex<double> twiddle = 1, acc = 0;
        for (std::size_t i = 0; i < n_; ++i) {
          acc += residual[i] * twiddle;
          twiddle *= step;
        }
        power += std::norm(acc * (2.0 / static_cast<double>(n_)));
        ++bins;
      }
    }
    if (bins >= 4 && s2 > 0) {
      result.colour_ratio =
          power / static_cast<double>(bins) / (4.0 * s2 / static_cast<double>(n_));
      result.colour_degrees_of_freedom = 2.0 * static_cast<double>(bins);
    }
    return result;
  }

 private:
  // Offset and harmonics of x by projection; the residual x minus them.
  ChannelFit project(std::span<const double> x, std::vector<double>& residual) const {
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
    return result;
  }

  std::size_t n_;
  int harmonics_;
  std::size_t roots_ = 0;    // n / g
  std::size_t periods_ = 0;  // periods / g
  std::vector<std::complex<double>> twiddle_;
  std::vector<double> ramp_;       // centred time of each sample
  std::vector<double> ramp_perp_;  // the ramp less its offset and harmonics
  ChannelFit ramp_fit_;            // the ramp's offset and harmonics
  double ramp_perp_norm2_ = 0;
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
    if (fit_drift) a(i, 1) = centred_time(ti, t_mid, half_span);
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
    fit.noise_rms = residual_rms(column, static_cast<std::size_t>(p));
    if (fit_drift) {
      fit.drift = 2 * beta(1, c);  // the column runs from -1 to 1
      fit.drift_standard_error = 2 * fit.noise_rms * r_inverse.row(1).norm();
    }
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
  const double change = std::abs(fit.drift);
  return change > options.drift_threshold_sigma * fit.drift_standard_error &&
         change > options.drift_min_relative * std::abs(fit.harmonics.front());
}

// A ratio of variances with nu degrees of freedom inside white noise's 99 % band.
bool inside_white_band(double ratio, double nu) {
  const auto [lo, hi] = reduced_chi_square_band_99(nu);
  return ratio >= lo && ratio <= hi;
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
    fits[0] = transform.fit(dwell.force_n, options.fit_linear_drift, options.colour_bins_each_side,
                            residual);
    fits[1] = transform.fit(dwell.displacement_m, options.fit_linear_drift,
                            options.colour_bins_each_side, residual);
    summary.method = FundamentalMethod::kSingleBinDft;
    summary.samples_used = window_n;
    summary.samples_dropped = n_total - window_n;
    n_periods = static_cast<double>(window_periods);
  } else {
    // The drift is always estimated, for its flag; it is removed from the estimate as asked.
    fits = least_squares_fit(dwell, harmonics, true);
    if (!options.fit_linear_drift) {
      auto kept = least_squares_fit(dwell, harmonics, false);
      for (std::size_t c = 0; c < 2; ++c) {
        kept[c].drift = fits[c].drift;
        kept[c].drift_standard_error = fits[c].drift_standard_error;
      }
      fits = std::move(kept);
    }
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
  const double white_k_variance = from_force[0][0] + from_displacement[0][0];
  const double white_k2_variance = from_force[1][1] + from_displacement[1][1];
  summary.white_k_uncertainty_n_per_m = std::sqrt(white_k_variance);
  summary.white_k2_uncertainty_n_per_m = std::sqrt(white_k2_variance);
  // The white-noise formula, each channel's share scaled by its noise's colour where that is
  // outside white noise's 99 % band (32 degrees of freedom on the rig's plan: a colour ratio
  // within 0.5-1.7 is white noise's scatter, and is not applied, since weights that scatter move a
  // fit whose residual holds any model error more than the noise does).
  const auto colour = [](const ChannelFit& fit) {
    return fit.colour_degrees_of_freedom > 0 &&
                   !inside_white_band(fit.colour_ratio, fit.colour_degrees_of_freedom)
               ? fit.colour_ratio
               : 1.0;
  };
  const double force_colour = colour(force), displacement_colour = colour(displacement);
  summary.colour_applied = force_colour != 1 || displacement_colour != 1;
  summary.colour_bins = static_cast<std::size_t>(force.colour_degrees_of_freedom / 2);
  summary.force_noise_colour = std::sqrt(force.colour_ratio);
  summary.displacement_noise_colour = std::sqrt(displacement.colour_ratio);
  point.k_uncertainty_n_per_m =
      std::sqrt(force_colour * from_force[0][0] + displacement_colour * from_displacement[0][0]);
  point.k2_uncertainty_n_per_m =
      std::sqrt(force_colour * from_force[1][1] + displacement_colour * from_displacement[1][1]);
  point.n_periods = n_periods;
  const auto thd = [](const std::vector<std::complex<double>>& phasors) {
    double distortion_power = 0;
    for (std::size_t h = 1; h < phasors.size(); ++h)
      distortion_power += std::norm(phasors[h]);
    return std::sqrt(distortion_power) / std::abs(phasors.front());
  };
  point.thd = thd(force.harmonics);
  point.displacement_thd = thd(displacement.harmonics);
  // y = Re(X1 e^{j w t}) + ... = |X1| sin(w t'), w t' = w t + arg X1 + pi / 2, so harmonic h is
  // Im(c_h |X1| e^{j h w t'}) with c_h = j X_h e^{-j h (arg X1 + pi / 2)} / |X1|.
  // Only harmonics above the noise count: white noise of RMS s puts about 2 s / sqrt(N) in every
  // bin, so 1 % noise alone gave a THD of 0.1 % (9 harmonics) and claimed a distorted drive in
  // 161 of 174 clean dwells. A harmonic counts above 4 times that.
  const double bin_noise =
      2 * displacement.noise_rms / std::sqrt(static_cast<double>(summary.samples_used));
  const std::size_t last = std::min<std::size_t>(displacement.harmonics.size(), kDriveHarmonics);
  double distortion = 0;
  for (std::size_t h = 2; h <= last; ++h) {
    const double size = std::abs(displacement.harmonics[h - 1]);
    if (size > 4 * bin_noise) distortion += size * size;
  }
  if (std::sqrt(distortion) > kDriveHarmonicsThd * std::abs(y1)) {
    const double shift = std::arg(y1) + std::numbers::pi / 2;
    for (std::size_t h = 2; h <= last; ++h) {
      point.drive_harmonics.push_back(std::complex<double>(0, 1) * displacement.harmonics[h - 1] *
                                      std::polar(1.0, -static_cast<double>(h) * shift) /
                                      std::abs(y1));
    }
  }
  point.force_drift_n = force.drift;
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
  require_finite(*point.displacement_thd, "the displacement's THD");
  require_finite(*point.force_drift_n, "the force's drift");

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
  message << ", " << harmonics << " harmonics, uncertainty from ";
  message << "the residual as white noise";
  if (summary.colour_bins > 0) {
    message << (summary.colour_applied ? " scaled to" : " (checked on") << " the noise in the "
            << 2 * summary.colour_bins << " bins beside the fundamental: force x"
            << summary.force_noise_colour << ", displacement x" << summary.displacement_noise_colour
            << (summary.colour_applied ? "" : ", white)");
  }
  if (options.fit_linear_drift) message << ", linear drift removed";
  message << "; flags:";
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
