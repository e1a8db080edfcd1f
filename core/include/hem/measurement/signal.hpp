#pragma once
// Dynamic stiffness from sine-dwell time signals: K* = F1 / Y1 (Eq. 1), the ratio of the
// fundamental phasors of force and displacement, with its standard uncertainty, the total
// harmonic distortion of the force and quality flags.
//
// Phasor convention: a channel x(t) = Re(X e^{j w (t - t0)}), t0 the first sample of the dwell,
// so X = c - j s for x = c cos(w (t - t0)) + s sin(w (t - t0)). Force and displacement are
// positive in the same direction (docs/formats.md), hence a spring has k > 0 and a force leading
// the displacement (a damper) has k' > 0.
//
// Two estimators of the fundamental and its harmonics:
// - single-bin DFT over the largest whole number of periods, when the samples are uniform and
//   that window is an integer number of samples (the rig's plan: 32 points per period); the
//   rectangle rule runs over the N samples of the window, so a duplicated end point (sample N,
//   in phase with sample 0) is dropped, not counted twice;
// - otherwise a linear least-squares fit of offset (+ linear drift, optional) + cosine and sine
//   at the fundamental and harmonics 2..H over all samples, which needs neither whole periods
//   nor uniform sampling.
// Both fit a linear drift of each channel's mean with the harmonics (a creeping load cell, a
// warming bridge) and remove it.
// Uncertainty: the residual of each channel after offset, drift and harmonics, divided by its
// degrees of freedom (samples - fitted parameters), propagated to first order through F1 / Y1
// with both channels noisy as white noise (a DFT bin: variance 2 sigma^2 / N on Re and Im of the
// amplitude; least squares: sigma^2 (A^T A)^-1). On the DFT path the residual's spectrum in the
// bins beside the fundamental's (the noise the fundamental sees) checks each channel's share,
// and scales it where the noise is not white.

#include <complex>
#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "hem/measurement/measurement.hpp"

namespace hem {

// Quality flags of a dwell, as they appear in FrfPoint::flags (and in the hem-frf `flags`
// column, if a writer chooses to emit one). A flag does not stop the estimate; it says why a
// point deserves a second look.
namespace dwell_flags {
// The record does not span a whole number of periods (beyond a duplicated end point). The
// estimate is then taken by least squares or over the whole periods that it does contain.
inline constexpr std::string_view kNotWholePeriods = "not_whole_periods";
// Some sample step differs from the mean step by more than Options::uniform_step_tolerance.
inline constexpr std::string_view kUnevenSampling = "uneven_sampling";
// A channel stays at its maximum or minimum for Options::clipping_run_samples samples in a row:
// a saturated transducer or amplifier flattens the peaks and biases the fundamental.
inline constexpr std::string_view kClipping = "clipping";
// The mean of a channel is not constant: the means of the first and last halves of the residual
// differ by more than Options::drift_threshold_sigma standard errors (a creeping preload,
// thermal drift of a bridge).
inline constexpr std::string_view kDrift = "drift";
// Fewer periods than Options::requested_periods went into the estimate.
inline constexpr std::string_view kFewPeriods = "few_periods";
// The measured displacement amplitude |Y1| is off the commanded one by more than
// Options::amplitude_tolerance (relative): the point belongs to another amplitude curve.
inline constexpr std::string_view kAmplitudeOff = "amplitude_off";
// The total harmonic distortion of the force exceeds Options::distortion_threshold: the mount
// is far from linear at this amplitude and K* describes only the fundamental.
inline constexpr std::string_view kHighDistortion = "high_distortion";
}  // namespace dwell_flags

struct DwellEstimationOptions {
  // Highest harmonic fitted (and used in the THD); capped below the Nyquist frequency, i.e.
  // h < samples_per_period / 2.
  int harmonics = 10;
  // Fit a linear drift of each channel's mean with the harmonics and remove it from the estimate
  // (both paths). A ramp over whole periods is not orthogonal to the harmonics: a force drifting
  // 2 N over 32 periods would move F1 by 2 / (32 pi) N in quadrature, 0.1 % of k' at 0.05 mm.
  // The drift is estimated and flagged either way.
  bool fit_linear_drift = true;
  // Take the least-squares path even where the DFT applies (to fit a drift, or to compare).
  bool force_least_squares = false;
  // Samples are uniform when every step is within this fraction of the mean step (printed
  // timestamps carry rounding of a fraction of a percent of the step).
  double uniform_step_tolerance = 1e-2;
  // A window is a whole number of periods when periods x samples_per_period is within this many
  // samples of an integer (leakage is then of the order tolerance / N, far below the noise).
  double whole_period_tolerance_samples = 1e-2;
  // The uncertainty of K* is the residual's RMS propagated as white noise, checked (DFT path)
  // against the residual's power in this many bins on each side of the fundamental's,
  // f (1 +- j / periods): where a channel's power there is outside white noise's 99 % band,
  // its share is scaled to it, so that correlated or coloured noise gives an honest sigma. 0
  // turns the check off.
  std::size_t colour_bins_each_side = 8;
  // Below this many periods in the estimate, the point is flagged few_periods (Table 3: 32).
  double requested_periods = 32;
  // Relative tolerance of the measured displacement amplitude against the commanded one.
  double amplitude_tolerance = 0.05;
  // THD of the force above which the point is flagged high_distortion.
  double distortion_threshold = 0.10;
  // Drift is flagged when the difference of the half means of a channel's residual exceeds
  // this many of its standard errors (2 sigma / sqrt(N) for white noise)...
  double drift_threshold_sigma = 5;
  // ...and this fraction of the channel's fundamental amplitude (so that rounding-level drift of
  // noise-free data is not flagged).
  double drift_min_relative = 1e-3;
  // A run of at least this many consecutive samples equal to a channel's extreme is clipping (a
  // sampled pure sine can repeat its peak value twice, never three times).
  std::size_t clipping_run_samples = 3;
};

// Which estimator produced the fundamentals.
enum class FundamentalMethod {
  kSingleBinDft,  // uniform samples, whole periods
  kLeastSquares,  // not whole periods, or uneven sampling
};

std::string_view to_string(FundamentalMethod method);

struct DwellEstimationSummary {
  FundamentalMethod method = FundamentalMethod::kSingleBinDft;
  std::size_t samples_used = 0;     // samples in the estimate
  std::size_t samples_dropped = 0;  // trailing samples beyond the whole periods (DFT path)
  int harmonics = 0;                // harmonics fitted, after the Nyquist cap
  double samples_per_period = 0;    // 1 / (f * mean step)
  // DFT bins beside the fundamental's, per channel, that checked the noise's colour (0: not
  // checked, least-squares path).
  std::size_t colour_bins = 0;
  // The noise's amplitude there over white noise's of the same RMS, per channel (1 for white
  // noise, 2.1 for AR(1) noise of coefficient 0.9 at 32 points per period).
  double force_noise_colour = 1;
  double displacement_noise_colour = 1;
  // Whether the uncertainties were scaled by a colour (it is outside white noise's band).
  bool colour_applied = false;
  // The white-noise formula's uncertainties.
  double white_k_uncertainty_n_per_m = 0;
  double white_k2_uncertainty_n_per_m = 0;
  std::string message;  // one line: the method chosen, why, and the flags
};

struct DwellEstimate {
  FrfPoint point;                                   // K*, uncertainties, thd, n_periods, flags
  std::complex<double> force_fundamental_n;         // F1 (phasor, time origin: first sample)
  std::complex<double> displacement_fundamental_m;  // Y1
  // Force phasors F_1..F_H (index h - 1); F_1 == force_fundamental_n.
  std::vector<std::complex<double>> force_harmonics_n;
  double force_mean_n = 0;         // fitted offset of the force (preload)
  double displacement_mean_m = 0;  // fitted offset of the displacement
  double force_noise_rms_n = 0;    // residual RMS, degrees-of-freedom corrected
  double displacement_noise_rms_m = 0;
  DwellEstimationSummary summary;
};

// K* of one dwell. Throws InvalidInput (naming the dwell's amplitude, frequency and line) on
// mismatched lengths, non-finite samples, non-increasing time, non-positive or non-finite
// commanded amplitude or frequency, fewer than 2 periods, 2 or fewer samples per period, or a
// displacement without a component at the excitation frequency.
DwellEstimate estimate_dwell(const DwellSignals& dwell, const DwellEstimationOptions& options = {});

// K* of each dwell, in order (the points of estimate_dwell).
std::vector<FrfPoint> estimate_frf(std::span<const DwellSignals> dwells,
                                   const DwellEstimationOptions& options = {});

}  // namespace hem
