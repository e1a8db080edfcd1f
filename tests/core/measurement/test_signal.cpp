// K* from sine-dwell signals: exactness of both estimators, bias and calibration of the
// uncertainty under noise, the quality flags and the rejection of bad input.

#include "hem/measurement/signal.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "hem/measurement/dynamic_properties.hpp"
#include "hem/support/error.hpp"
#include "hem_test.hpp"

namespace hem {
namespace {

using hem::test::near_rel;
using namespace std::complex_literals;

// A synthetic dwell: y = A cos(theta + alpha) + y0, f = Re(K A e^{j(theta + alpha)}) + harmonics
// + f0 (+ drift, noise, clipping), theta = w (t - start).
struct Synthetic {
  std::complex<double> stiffness_n_per_m = 2.0e5 + 8.0e4i;
  double commanded_amplitude_m = 1e-3;
  double amplitude_m = 1e-3;
  double frequency_hz = 12.5;
  double periods = 32;
  double points_per_period = 32;
  bool end_point = false;  // one more sample, at the end of the last period
  double start_s = 0.37;
  double phase_rad = 0.3;
  std::vector<std::pair<int, std::complex<double>>> force_harmonics_n;
  double force_offset_n = -500;
  double displacement_offset_m = 2e-4;
  double step_jitter = 0;     // uniform time jitter, fraction of the step
  double noise_fraction = 0;  // white noise on each channel, fraction of its RMS
  double force_drift_n = 0;   // linear change of the force mean over the record
  // AR(1) coefficient of the noise on both channels (0: white); the noise keeps its variance.
  double noise_ar1 = 0;
  std::vector<std::pair<int, std::complex<double>>> displacement_harmonics_m;
  double force_clip_n = std::numeric_limits<double>::infinity();  // |f| limit
  std::size_t first_line = 0;
};

DwellSignals make(const Synthetic& s, std::mt19937_64& rng) {
  const auto n = static_cast<std::size_t>(std::llround(s.periods * s.points_per_period)) +
                 (s.end_point ? 1 : 0);
  const double step = 1.0 / (s.frequency_hz * s.points_per_period);
  const double omega = 2.0 * std::numbers::pi * s.frequency_hz;
  const double duration = static_cast<double>(n) * step;
  std::uniform_real_distribution<double> jitter(-0.5, 0.5);
  std::normal_distribution<double> unit(0.0, 1.0);
  const double y_sd = s.noise_fraction * s.amplitude_m / std::sqrt(2.0);
  const double f_sd =
      s.noise_fraction * std::abs(s.stiffness_n_per_m) * s.amplitude_m / std::sqrt(2.0);
  DwellSignals d;
  d.amplitude_m = s.commanded_amplitude_m;
  d.frequency_hz = s.frequency_hz;
  d.first_line = s.first_line;
  double force_noise = 0, displacement_noise = 0;  // AR(1) states
  for (std::size_t i = 0; i < n; ++i) {
    double t = s.start_s + static_cast<double>(i) * step;
    if (s.step_jitter > 0 && i > 0) t += s.step_jitter * step * jitter(rng);
    const double theta = omega * (t - s.start_s);
    const std::complex<double> y1 = s.amplitude_m * std::polar(1.0, theta + s.phase_rad);
    double f = (s.stiffness_n_per_m * y1).real() + s.force_offset_n +
               s.force_drift_n * (t - s.start_s) / duration;
    for (const auto& [h, amplitude] : s.force_harmonics_n)
      f += (amplitude * std::polar(1.0, h * theta)).real();
    double y = y1.real() + s.displacement_offset_m;
    for (const auto& [h, amplitude] : s.displacement_harmonics_m) {
      const std::complex<double> yh = amplitude * std::polar(1.0, h * theta);
      y += yh.real();
      f += (s.stiffness_n_per_m * yh).real();  // a linear mount: the same K* at every harmonic
    }
    if (s.noise_fraction > 0) {
      const double innovation = std::sqrt(1 - s.noise_ar1 * s.noise_ar1);
      force_noise = s.noise_ar1 * force_noise + innovation * unit(rng);
      displacement_noise = s.noise_ar1 * displacement_noise + innovation * unit(rng);
      f += f_sd * force_noise;
      y += y_sd * displacement_noise;
    }
    f = std::clamp(f, -s.force_clip_n, s.force_clip_n);
    d.time_s.push_back(t);
    d.displacement_m.push_back(y);
    d.force_n.push_back(f);
  }
  return d;
}

DwellSignals make(const Synthetic& s) {
  std::mt19937_64 rng(1);
  return make(s, rng);
}

bool has_flag(const FrfPoint& p, std::string_view flag) {
  return std::find(p.flags.begin(), p.flags.end(), flag) != p.flags.end();
}

std::string error_of(const DwellSignals& d) {
  try {
    (void)estimate_dwell(d);
  } catch (const InvalidInput& e) {
    return e.what();
  }
  return "(no InvalidInput thrown)";
}

Synthetic with_harmonics() {
  Synthetic s;
  s.force_harmonics_n = {{2, 12.0 - 5.0i}, {3, -4.0 + 3.0i}, {5, 1.5i}};
  return s;
}

// ---- Exactness on noise-free sines ----

TEST(DwellEstimate, DftIsExactOnWholePeriodsWithHarmonics) {
  const Synthetic s = with_harmonics();
  const DwellEstimate e = estimate_dwell(make(s));
  EXPECT_EQ(e.summary.method, FundamentalMethod::kSingleBinDft);
  EXPECT_EQ(e.summary.samples_used, 1024u);
  EXPECT_EQ(e.summary.samples_dropped, 0u);
  EXPECT_EQ(e.summary.harmonics, 10);
  EXPECT_TRUE(near_rel(e.point.stiffness_n_per_m, s.stiffness_n_per_m, 1e-12));
  EXPECT_TRUE(
      near_rel(e.displacement_fundamental_m, s.amplitude_m * std::polar(1.0, s.phase_rad), 1e-12));
  ASSERT_EQ(e.force_harmonics_n.size(), 10u);
  EXPECT_TRUE(near_rel(e.force_harmonics_n[1], s.force_harmonics_n[0].second, 1e-11));
  EXPECT_TRUE(near_rel(e.force_harmonics_n[2], s.force_harmonics_n[1].second, 1e-11));
  EXPECT_TRUE(near_rel(e.force_harmonics_n[4], s.force_harmonics_n[2].second, 1e-10));
  EXPECT_LT(std::abs(e.force_harmonics_n[3]), 1e-10);
  EXPECT_TRUE(near_rel(e.force_mean_n, s.force_offset_n, 1e-12));
  EXPECT_TRUE(near_rel(e.displacement_mean_m, s.displacement_offset_m, 1e-12));
  const double thd = std::sqrt(std::norm(12.0 - 5.0i) + std::norm(-4.0 + 3.0i) + 1.5 * 1.5) /
                     (std::abs(s.stiffness_n_per_m) * s.amplitude_m);
  ASSERT_TRUE(e.point.thd.has_value());
  EXPECT_TRUE(near_rel(*e.point.thd, thd, 1e-10));
  EXPECT_EQ(e.point.n_periods, 32.0);
  EXPECT_TRUE(e.point.flags.empty()) << e.summary.message;
  // Noise-free: the uncertainty is at rounding level.
  EXPECT_LT(*e.point.k_uncertainty_n_per_m, 1e-9 * std::abs(s.stiffness_n_per_m));
}

TEST(DwellEstimate, DftCountsADuplicatedEndPointOnce) {
  Synthetic s = with_harmonics();
  s.end_point = true;  // 1025 samples, the last in phase with the first
  const DwellEstimate e = estimate_dwell(make(s));
  EXPECT_EQ(e.summary.method, FundamentalMethod::kSingleBinDft);
  EXPECT_EQ(e.summary.samples_used, 1024u);
  EXPECT_EQ(e.summary.samples_dropped, 1u);
  // The N + 1 rectangle rule would be off by about 1/N = 1e-3 here.
  EXPECT_TRUE(near_rel(e.point.stiffness_n_per_m, s.stiffness_n_per_m, 1e-12));
  EXPECT_FALSE(has_flag(e.point, dwell_flags::kNotWholePeriods)) << e.summary.message;
}

TEST(DwellEstimate, DftDropsATrailingPartialPeriod) {
  Synthetic s = with_harmonics();
  s.periods = 32.5;
  const DwellEstimate e = estimate_dwell(make(s));
  EXPECT_EQ(e.summary.method, FundamentalMethod::kSingleBinDft);
  EXPECT_EQ(e.summary.samples_used, 1024u);
  EXPECT_EQ(e.summary.samples_dropped, 16u);
  EXPECT_EQ(e.point.n_periods, 32.0);
  EXPECT_TRUE(near_rel(e.point.stiffness_n_per_m, s.stiffness_n_per_m, 1e-12));
  EXPECT_TRUE(has_flag(e.point, dwell_flags::kNotWholePeriods));
}

TEST(DwellEstimate, DftWorksWithAFractionalNumberOfPointsPerPeriod) {
  Synthetic s = with_harmonics();
  s.points_per_period = 25.6;  // 30 periods are 768 samples
  s.periods = 30;
  const DwellEstimate e = estimate_dwell(make(s));
  EXPECT_EQ(e.summary.method, FundamentalMethod::kSingleBinDft) << e.summary.message;
  EXPECT_EQ(e.summary.samples_used, 768u);
  EXPECT_EQ(e.summary.harmonics, 10);
  EXPECT_TRUE(near_rel(e.point.stiffness_n_per_m, s.stiffness_n_per_m, 1e-12));
  EXPECT_TRUE(near_rel(e.force_harmonics_n[2], s.force_harmonics_n[1].second, 1e-10));
  EXPECT_FALSE(has_flag(e.point, dwell_flags::kNotWholePeriods));
}

TEST(DwellEstimate, LeastSquaresIsExactOnNonWholePeriodsWithHarmonics) {
  Synthetic s = with_harmonics();
  s.points_per_period = 31.7;  // no whole number of periods is a whole number of samples soon
  s.periods = 32.3;
  const DwellEstimate e = estimate_dwell(make(s));
  EXPECT_EQ(e.summary.method, FundamentalMethod::kLeastSquares) << e.summary.message;
  EXPECT_TRUE(near_rel(e.point.stiffness_n_per_m, s.stiffness_n_per_m, 1e-12));
  EXPECT_TRUE(near_rel(e.force_harmonics_n[1], s.force_harmonics_n[0].second, 1e-10));
  EXPECT_TRUE(near_rel(e.force_mean_n, s.force_offset_n, 1e-12));
  EXPECT_TRUE(has_flag(e.point, dwell_flags::kNotWholePeriods));
  EXPECT_FALSE(has_flag(e.point, dwell_flags::kUnevenSampling));
  EXPECT_TRUE(near_rel(*e.point.n_periods, 1024.0 / 31.7, 1e-12));
}

TEST(DwellEstimate, LeastSquaresIsExactOnUnevenSamplingWithHarmonics) {
  Synthetic s = with_harmonics();
  s.step_jitter = 0.4;
  const DwellEstimate e = estimate_dwell(make(s));
  EXPECT_EQ(e.summary.method, FundamentalMethod::kLeastSquares);
  EXPECT_TRUE(near_rel(e.point.stiffness_n_per_m, s.stiffness_n_per_m, 1e-12));
  EXPECT_TRUE(near_rel(e.force_harmonics_n[2], s.force_harmonics_n[1].second, 1e-10));
  EXPECT_TRUE(has_flag(e.point, dwell_flags::kUnevenSampling));
}

TEST(DwellEstimate, LeastSquaresWithDriftTermIsExactUnderDrift) {
  Synthetic s = with_harmonics();
  s.force_drift_n = 40;
  DwellEstimationOptions options;
  options.force_least_squares = true;
  options.fit_linear_drift = true;
  const DwellEstimate e = estimate_dwell(make(s), options);
  EXPECT_EQ(e.summary.method, FundamentalMethod::kLeastSquares);
  EXPECT_TRUE(near_rel(e.point.stiffness_n_per_m, s.stiffness_n_per_m, 1e-12));
  EXPECT_TRUE(has_flag(e.point, dwell_flags::kDrift));  // fitted, and still reported
}

// The sign convention from the physics, not from the generator: f = k y + b dy/dt.
TEST(DwellEstimate, SpringAndDamperGivePositiveKAndKPrime) {
  const double k = 1.5e5, b = 300.0, a = 1e-3, f_hz = 20.0, w = 2.0 * std::numbers::pi * f_hz;
  for (const bool least_squares : {false, true}) {
    DwellSignals d;
    d.amplitude_m = a;
    d.frequency_hz = f_hz;
    for (int i = 0; i < 32 * 32; ++i) {
      const double t = i / (32.0 * f_hz);
      d.time_s.push_back(t);
      d.displacement_m.push_back(a * std::sin(w * t));
      d.force_n.push_back(k * a * std::sin(w * t) + b * a * w * std::cos(w * t));
    }
    DwellEstimationOptions options;
    options.force_least_squares = least_squares;
    const DwellEstimate e = estimate_dwell(d, options);
    EXPECT_TRUE(near_rel(e.point.stiffness_n_per_m, std::complex<double>(k, w * b), 1e-12));
    const DynamicProperties p = dynamic_properties(e.point.stiffness_n_per_m, f_hz);
    EXPECT_TRUE(near_rel(p.damping_ns_per_m, b, 1e-12));
    EXPECT_GT(p.loss_angle_rad, 0.0);
  }
}

TEST(DwellEstimate, HarmonicsAreCappedBelowNyquist) {
  Synthetic s;
  s.points_per_period = 8;  // harmonics 1..3; the 4th is the Nyquist frequency
  const DwellEstimate e = estimate_dwell(make(s));
  EXPECT_EQ(e.summary.harmonics, 3);
  EXPECT_EQ(e.force_harmonics_n.size(), 3u);
  EXPECT_TRUE(near_rel(e.point.stiffness_n_per_m, s.stiffness_n_per_m, 1e-12));
}

// ---- Under noise: bias and calibration of the uncertainty ----

struct MonteCarlo {
  int runs = 0;
  double mean_k_error = 0, mean_k2_error = 0;        // N/m
  double sd_k_error = 0, sd_k2_error = 0;            // N/m
  double within_1sigma_k = 0, within_1sigma_k2 = 0;  // fractions
  double mean_force_noise_ratio = 0;                 // estimated / true noise RMS
};

MonteCarlo monte_carlo(Synthetic s, int runs, FundamentalMethod expected) {
  s.noise_fraction = 0.01;
  const double f_sd =
      s.noise_fraction * std::abs(s.stiffness_n_per_m) * s.amplitude_m / std::sqrt(2.0);
  std::mt19937_64 rng(20070703);
  MonteCarlo m;
  m.runs = runs;
  double sum_k = 0, sum_k2 = 0, sum_k_sq = 0, sum_k2_sq = 0;
  int in_k = 0, in_k2 = 0;
  for (int r = 0; r < runs; ++r) {
    const DwellEstimate e = estimate_dwell(make(s, rng));
    EXPECT_EQ(e.summary.method, expected);
    const std::complex<double> error = e.point.stiffness_n_per_m - s.stiffness_n_per_m;
    sum_k += error.real();
    sum_k2 += error.imag();
    sum_k_sq += error.real() * error.real();
    sum_k2_sq += error.imag() * error.imag();
    in_k += std::abs(error.real()) < *e.point.k_uncertainty_n_per_m;
    in_k2 += std::abs(error.imag()) < *e.point.k2_uncertainty_n_per_m;
    m.mean_force_noise_ratio += e.force_noise_rms_n / f_sd / runs;
  }
  const double n = runs;
  m.mean_k_error = sum_k / n;
  m.mean_k2_error = sum_k2 / n;
  m.sd_k_error = std::sqrt((sum_k_sq - n * m.mean_k_error * m.mean_k_error) / (n - 1));
  m.sd_k2_error = std::sqrt((sum_k2_sq - n * m.mean_k2_error * m.mean_k2_error) / (n - 1));
  m.within_1sigma_k = in_k / n;
  m.within_1sigma_k2 = in_k2 / n;
  return m;
}

void expect_unbiased_and_calibrated(const MonteCarlo& m) {
  const double se_k = m.sd_k_error / std::sqrt(m.runs), se_k2 = m.sd_k2_error / std::sqrt(m.runs);
  EXPECT_LT(std::abs(m.mean_k_error), 3.5 * se_k) << "mean k error " << m.mean_k_error;
  EXPECT_LT(std::abs(m.mean_k2_error), 3.5 * se_k2) << "mean k' error " << m.mean_k2_error;
  EXPECT_NEAR(m.within_1sigma_k, 0.68, 0.07);
  EXPECT_NEAR(m.within_1sigma_k2, 0.68, 0.07);
  EXPECT_NEAR(m.mean_force_noise_ratio, 1.0, 0.02);
  std::printf(
      "    %d runs: |k - k_true| < u_k in %.1f %%, |k' - k'_true| < u_k' in %.1f %%; "
      "mean errors %.3g, %.3g N/m (standard errors %.3g, %.3g)\n",
      m.runs, 100 * m.within_1sigma_k, 100 * m.within_1sigma_k2, m.mean_k_error, m.mean_k2_error,
      se_k, se_k2);
}

TEST(DwellEstimate, DftIsUnbiasedAndItsUncertaintyCalibrated) {
  expect_unbiased_and_calibrated(
      monte_carlo(with_harmonics(), 1000, FundamentalMethod::kSingleBinDft));
}

TEST(DwellEstimate, LeastSquaresIsUnbiasedAndItsUncertaintyCalibrated) {
  Synthetic s = with_harmonics();
  s.points_per_period = 31.7;
  s.periods = 32.3;
  s.step_jitter = 0.3;
  expect_unbiased_and_calibrated(monte_carlo(s, 500, FundamentalMethod::kLeastSquares));
}

// On uniform whole periods the least-squares columns are orthogonal, so both estimators are the
// same projection and must agree on noisy data too, uncertainties included.
TEST(DwellEstimate, BothPathsAgreeOnTheSameNoisyDwell) {
  Synthetic s = with_harmonics();
  s.noise_fraction = 0.01;
  const DwellSignals d = make(s);
  DwellEstimationOptions ls;
  ls.force_least_squares = true;
  const DwellEstimate a = estimate_dwell(d), b = estimate_dwell(d, ls);
  EXPECT_TRUE(near_rel(a.point.stiffness_n_per_m, b.point.stiffness_n_per_m, 1e-10));
  EXPECT_TRUE(near_rel(*a.point.k_uncertainty_n_per_m, *b.point.k_uncertainty_n_per_m, 1e-8));
  EXPECT_TRUE(near_rel(*a.point.k2_uncertainty_n_per_m, *b.point.k2_uncertainty_n_per_m, 1e-8));
  // The DFT path checks the noise's colour in 16 bins; white noise is found white.
  EXPECT_EQ(a.summary.colour_bins, 16u);
  EXPECT_EQ(b.summary.colour_bins, 0u);
  EXPECT_FALSE(a.summary.colour_applied);
  EXPECT_NEAR(a.summary.force_noise_colour, 1.0, 0.3);
  EXPECT_NEAR(a.summary.displacement_noise_colour, 1.0, 0.3);
  EXPECT_NE(a.summary.message.find("(checked on the noise in the 32 bins beside the fundamental"),
            std::string::npos)
      << a.summary.message;
}

// Noise correlated from sample to sample (AR(1), coefficient 0.9: 4.3 times the white power at
// the fundamental of a 32-point period) is what a rig's anti-alias filter and a drifting bridge
// give. The spectrum beside the fundamental sees it; the white-noise formula understates sigma by
// 2.
TEST(DwellEstimate, CorrelatedNoiseGetsAnHonestUncertainty) {
  Synthetic s = with_harmonics();
  s.noise_fraction = 0.01;
  s.noise_ar1 = 0.9;
  std::mt19937_64 rng(11);
  const int runs = 400;
  int within = 0, within_white = 0, applied = 0;
  double ratio = 0;
  for (int r = 0; r < runs; ++r) {
    const DwellEstimate e = estimate_dwell(make(s, rng));
    const std::complex<double> error = e.point.stiffness_n_per_m - s.stiffness_n_per_m;
    within += std::abs(error.real()) < *e.point.k_uncertainty_n_per_m;
    within += std::abs(error.imag()) < *e.point.k2_uncertainty_n_per_m;
    within_white += std::abs(error.real()) < e.summary.white_k_uncertainty_n_per_m;
    within_white += std::abs(error.imag()) < e.summary.white_k2_uncertainty_n_per_m;
    ratio += *e.point.k_uncertainty_n_per_m / e.summary.white_k_uncertainty_n_per_m / runs;
    applied += e.summary.colour_applied;
  }
  EXPECT_EQ(applied, runs);
  EXPECT_NEAR(within / (2.0 * runs), 0.68, 0.05);
  EXPECT_LT(within_white / (2.0 * runs), 0.45);
  EXPECT_NEAR(ratio, std::sqrt(4.27), 0.15);
  std::printf(
      "    AR(1) 0.9: within 1 sigma %.1f %% (coloured), %.1f %% (white formula); sigma ratio "
      "%.2f\n",
      100 * within / (2.0 * runs), 100 * within_white / (2.0 * runs), ratio);
}

// A force drifting 2 N over the dwell (a load cell warming up) leaks into the fundamental's
// quadrature, 2 / (32 pi) N; the drift term removes it, and the point reports the drift.
TEST(DwellEstimate, AForceDriftIsRemovedFromKStarAndReported) {
  Synthetic s;
  s.amplitude_m = s.commanded_amplitude_m = 5e-5;  // 0.05 mm: F1 about 11 N
  s.force_drift_n = 2;
  s.force_offset_n = 5;
  const DwellSignals d = make(s);
  DwellEstimationOptions kept;
  kept.fit_linear_drift = false;
  for (const bool least_squares : {false, true}) {
    DwellEstimationOptions removed;
    removed.force_least_squares = kept.force_least_squares = least_squares;
    const DwellEstimate e = estimate_dwell(d, removed), biased = estimate_dwell(d, kept);
    EXPECT_TRUE(near_rel(e.point.stiffness_n_per_m, s.stiffness_n_per_m, 1e-9))
        << e.point.stiffness_n_per_m;
    // Without the term: 2 / (32 pi) N over 5e-5 m in quadrature, 400 N/m.
    EXPECT_NEAR(std::abs(biased.point.stiffness_n_per_m - s.stiffness_n_per_m),
                2 / (32 * std::numbers::pi) / 5e-5, 5.0);
    EXPECT_NEAR(*e.point.force_drift_n, 2.0 * (1 - 1.0 / 1024), 1e-6);
    EXPECT_NEAR(*biased.point.force_drift_n, 2.0 * (1 - 1.0 / 1024), 1e-6);
    EXPECT_NEAR(e.force_mean_n, 5 + 1.0 - 1.0 / 1024, 1e-6);
  }
}

// The drive's distortion: a displacement with 2 % second and 1 % third harmonic has a THD of
// sqrt(5) %, reported; on a linear mount K* from the fundamentals stays exact.
TEST(DwellEstimate, TheDrivesDistortionIsReportedAndLeavesKStarUnbiased) {
  Synthetic s;
  s.displacement_harmonics_m = {{2, 2e-5}, {3, 1e-5i}};
  const DwellEstimate e = estimate_dwell(make(s));
  EXPECT_NEAR(*e.point.displacement_thd, std::sqrt(5e-4), 1e-9);
  EXPECT_TRUE(near_rel(e.point.stiffness_n_per_m, s.stiffness_n_per_m, 1e-9));
}

// ---- Quality flags ----

TEST(DwellFlags, NoneOnCleanNoisyData) {
  std::mt19937_64 rng(7);
  for (int r = 0; r < 20; ++r) {
    Synthetic s = with_harmonics();
    s.noise_fraction = 0.01;
    const DwellEstimate e = estimate_dwell(make(s, rng));
    EXPECT_TRUE(e.point.flags.empty()) << e.summary.message;
  }
}

TEST(DwellFlags, Clipping) {
  Synthetic s;
  s.noise_fraction = 0.001;
  s.force_offset_n = 0;
  s.force_clip_n = 0.95 * std::abs(s.stiffness_n_per_m) * s.amplitude_m;
  EXPECT_TRUE(has_flag(estimate_dwell(make(s)).point, dwell_flags::kClipping));
  s.force_clip_n = 1.05 * std::abs(s.stiffness_n_per_m) * s.amplitude_m;
  EXPECT_FALSE(has_flag(estimate_dwell(make(s)).point, dwell_flags::kClipping));
}

TEST(DwellFlags, Drift) {
  Synthetic s;
  s.noise_fraction = 0.01;
  s.force_drift_n = 20;  // 10 % of the force amplitude over the record
  EXPECT_TRUE(has_flag(estimate_dwell(make(s)).point, dwell_flags::kDrift));
  s.force_drift_n = 0.2;  // within the noise
  EXPECT_FALSE(has_flag(estimate_dwell(make(s)).point, dwell_flags::kDrift));
  // ...and on the least-squares path.
  s.force_drift_n = 20;
  s.step_jitter = 0.3;
  EXPECT_TRUE(has_flag(estimate_dwell(make(s)).point, dwell_flags::kDrift));
}

TEST(DwellFlags, FewPeriods) {
  Synthetic s;
  s.periods = 8;
  const DwellEstimate e = estimate_dwell(make(s));
  EXPECT_TRUE(has_flag(e.point, dwell_flags::kFewPeriods));
  EXPECT_TRUE(near_rel(e.point.stiffness_n_per_m, s.stiffness_n_per_m, 1e-12));
  DwellEstimationOptions options;
  options.requested_periods = 8;
  EXPECT_FALSE(has_flag(estimate_dwell(make(s), options).point, dwell_flags::kFewPeriods));
}

TEST(DwellFlags, AmplitudeOff) {
  Synthetic s;
  s.amplitude_m = 1.08e-3;  // commanded 1 mm
  EXPECT_TRUE(has_flag(estimate_dwell(make(s)).point, dwell_flags::kAmplitudeOff));
  s.amplitude_m = 0.97e-3;
  EXPECT_FALSE(has_flag(estimate_dwell(make(s)).point, dwell_flags::kAmplitudeOff));
}

TEST(DwellFlags, HighDistortion) {
  Synthetic s;
  const double f1 = std::abs(s.stiffness_n_per_m) * s.amplitude_m;
  s.force_harmonics_n = {{3, 0.15 * f1}};
  const DwellEstimate e = estimate_dwell(make(s));
  EXPECT_TRUE(has_flag(e.point, dwell_flags::kHighDistortion));
  EXPECT_TRUE(near_rel(*e.point.thd, 0.15, 1e-12));
  s.force_harmonics_n = {{3, 0.05 * f1}};
  EXPECT_FALSE(has_flag(estimate_dwell(make(s)).point, dwell_flags::kHighDistortion));
}

// ---- Bad input ----

TEST(DwellInput, RejectedWithTheDwellNamed) {
  Synthetic s;
  s.first_line = 42;
  const DwellSignals good = make(s);
  const auto expect_error = [](const DwellSignals& d, const std::string& why) {
    const std::string message = error_of(d);
    EXPECT_NE(message.find("1 mm"), std::string::npos) << message;
    EXPECT_NE(message.find("12.5 Hz"), std::string::npos) << message;
    EXPECT_NE(message.find("line 42"), std::string::npos) << message;
    EXPECT_NE(message.find(why), std::string::npos) << message;
  };
  DwellSignals d = good;
  d.force_n.pop_back();
  expect_error(d, "different lengths");
  d = good;
  d.time_s.resize(48);  // 1.5 periods
  d.displacement_m.resize(48);
  d.force_n.resize(48);
  expect_error(d, "fewer than 2 periods");
  d = good;
  d.displacement_m[100] = std::numeric_limits<double>::quiet_NaN();
  expect_error(d, "non-finite sample at row 101");
  d = good;
  d.force_n[7] = std::numeric_limits<double>::infinity();
  expect_error(d, "non-finite sample at row 8");
  d = good;
  d.time_s[10] = d.time_s[9];
  expect_error(d, "time does not increase at row 11");
  d = good;
  d.time_s[10] = d.time_s[9] - 1e-4;
  expect_error(d, "time does not increase at row 11");
  d = good;
  std::fill(d.displacement_m.begin(), d.displacement_m.end(), 0.0);
  expect_error(d, "no component at the frequency");
  // A displacement that sits still off zero leaves a round-off residue in the bin, no motion.
  d = good;
  std::fill(d.displacement_m.begin(), d.displacement_m.end(), 4e-4);
  expect_error(d, "the displacement has no component at the frequency");
  // A load cell that reads zero: K* = 0 and no THD (it was written as a row without one).
  d = good;
  std::fill(d.force_n.begin(), d.force_n.end(), 0.0);
  expect_error(d, "the force has no component at the frequency");
  // Finite samples whose estimate overflows: the uncertainties were nan and inf.
  d = good;
  for (double& y : d.displacement_m)
    y *= 1e-297;
  expect_error(d, "the uncertainty of k is not a finite number (");
  d = good;
  for (double& f : d.force_n)
    f *= 1e198;
  expect_error(d, "the uncertainty of k is not a finite number (");

  d = good;
  d.frequency_hz = 0;
  EXPECT_NE(error_of(d).find("frequency must be positive"), std::string::npos) << error_of(d);
  d = good;
  d.amplitude_m = -1e-3;
  EXPECT_NE(error_of(d).find("amplitude must be positive"), std::string::npos) << error_of(d);
  d = good;
  d.first_line = 0;  // not from a file: no line in the message
  d.force_n.pop_back();
  EXPECT_EQ(error_of(d).find("line"), std::string::npos) << error_of(d);
}

TEST(DwellInput, TwoPeriodsAreEnough) {
  Synthetic s;
  s.periods = 2;
  const DwellEstimate e = estimate_dwell(make(s));
  EXPECT_TRUE(near_rel(e.point.stiffness_n_per_m, s.stiffness_n_per_m, 1e-12));
  EXPECT_TRUE(has_flag(e.point, dwell_flags::kFewPeriods));
}

// ---- Many dwells ----

TEST(EstimateFrf, OnePointPerDwellInOrder) {
  std::vector<DwellSignals> dwells;
  std::vector<std::complex<double>> truth;
  for (int i = 0; i < 4; ++i) {
    Synthetic s;
    s.frequency_hz = 5.0 + 10.0 * i;
    s.stiffness_n_per_m = {2.0e5 + 1e4 * i, 5e3 * i};
    truth.push_back(s.stiffness_n_per_m);
    dwells.push_back(make(s));
  }
  const std::vector<FrfPoint> points = estimate_frf(dwells);
  ASSERT_EQ(points.size(), 4u);
  for (std::size_t i = 0; i < points.size(); ++i) {
    EXPECT_EQ(points[i].frequency_hz, dwells[i].frequency_hz);
    EXPECT_EQ(points[i].amplitude_m, dwells[i].amplitude_m);
    EXPECT_TRUE(near_rel(points[i].stiffness_n_per_m, truth[i], 1e-12));
  }
}

}  // namespace
}  // namespace hem
