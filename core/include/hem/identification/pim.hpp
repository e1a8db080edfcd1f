#pragma once
// The paper's parameter identification method (PIM, Fan & Lu 2007, Sections 2.3-2.5, 4, 5;
// docs/model.md "Parameter identification method"), one step per function with explicit inputs, and
// two additions beyond the paper: the piston area corrected for the bias of the paper's k_inf
// (the model's own 50-200 Hz mean of k sits above kr + Ap^2 Ku), and Ap^2 Ku from the fixed
// points P and Q alone as an independent cross-check. SI units throughout.

#include <optional>
#include <span>
#include <vector>

#include "hem/measurement/measurement.hpp"
#include "hem/model/params.hpp"

namespace hem {

// ---- Steps 1-4: closed forms ----

// Ku = (2 pi fn)^2 rho li / Ai: Eq. (18) with Kl = 0 (the crimpled bellow), the paper's Eq. (3).
double chamber_stiffness_from_natural_frequency(double fn_hz, double rho_kg_per_m3, double li_m,
                                                double Ai_m2);

// Ap = sqrt((k_inf - kr) / Ku), from k_inf = kr + Ap^2 Ku (Eqs. 5, 30). Throws NumericalFailure
// unless k_inf > kr.
double piston_area_from_high_band(double k_inf_n_per_m, double kr_n_per_m, double Ku_n_per_m5);

// The equivalent length of an orifice, li = Ai Ku / (rho (2 pi fq)^2): Eq. (3) solved for li
// (Section 2.4; longer than the physical length because of the jet).
double equivalent_track_length(double fq_hz, double Ai_m2, double Ku_n_per_m5,
                               double rho_kg_per_m3);

// ---- Means of measured curves ----

// A mean of measured values with its standard uncertainty and the spread of the values.
struct MeasuredMean {
  double value = 0;
  double uncertainty = 0;  // of the mean: sd / sqrt(n), or from the points' own uncertainties
  double sd = 0;           // standard deviation of the values (what the paper prints as "sd")
  int count = 0;
};

// The distinct amplitudes of a set of points (relative tolerance 1e-6), ascending.
std::vector<double> distinct_amplitudes(std::span<const FrfPoint> points);

// The points of one amplitude curve, by ascending frequency.
std::vector<FrfPoint> amplitude_curve(std::span<const FrfPoint> points, double amplitude_m);

// k_inf of the paper: the mean in-phase stiffness over [lo_hz, hi_hz] at the smallest amplitude
// with points in that band (Section 2.4: 50-200 Hz at small amplitude). Its uncertainty is the
// noise of the mean (from the points' k uncertainties, else sd / sqrt(n)); the sd also holds the
// curve's own variation over the band. Throws InvalidInput if no point lies in the band.
struct HighBandMean {
  MeasuredMean k_inf;
  double amplitude_m = 0;
  std::vector<double> frequencies_hz;  // the points averaged
};
HighBandMean high_band_inphase_mean(std::span<const FrfPoint> points, double lo_hz = 50,
                                    double hi_hz = 200);

// kr and br of the main-rubber-only mount (samples 7-8, Section 2.2.1): the means of k and of
// b = k' / omega over every point.
struct RubberProperties {
  MeasuredMean kr_n_per_m;
  MeasuredMean br_ns_per_m;
};
struct RubberOptions {
  // A rubber-only mount has nearly constant k; a relative sd of k above this means the data
  // carry a fluid resonance (an HEM passed as rubber), which is refused. An HEM's k varies by
  // 30-60 % over 20-200 Hz; a rubber part on a rig with an uncancelled 40 g at its top, or a
  // viscoelastic rubber, by 10-15 % (10 % refused such a part in the nuisance study).
  double max_relative_sd_of_k = 0.2;
};
RubberProperties rubber_properties(std::span<const FrfPoint> points,
                                   const RubberOptions& options = {});

// The out-of-phase stiffness of one amplitude curve at frequency f, interpolated from the
// measured points by the cubic through the four nearest (three or two at the ends of the
// curve), with its uncertainty from the points' k' uncertainties. Throws InvalidInput if f lies
// outside the curve's frequencies.
struct InterpolatedValue {
  double value = 0;
  double uncertainty = 0;
};
InterpolatedValue out_of_phase_stiffness_at(std::span<const FrfPoint> curve, double frequency_hz);
// The same for the in-phase stiffness k.
InterpolatedValue inphase_stiffness_at(std::span<const FrfPoint> curve, double frequency_hz);

// ---- Step 5: Df (Eqs. 44-47) ----

// k'1, the out-of-phase stiffness at f = fn for one amplitude.
struct ResonanceLoss {
  double amplitude_m = 0;
  double k2_n_per_m = 0;
  double k2_uncertainty_n_per_m = 0;
};

struct LocalLossFit {
  double Df = 0;
  double Df_uncertainty = 0;         // propagated from the k'1 uncertainties
  std::vector<double> amplitudes_m;  // Y1 of each point
  std::vector<double> Df_per_point;  // y / x of each amplitude (their spread shows misfit)
  std::vector<double> x, y;          // abscissae and ordinates of Eq. (47)
};

// Df by the least squares of Eq. (47) through the origin over the amplitudes:
//     4 Df D0 (Ap / (rho li)) Ku Y1 = G^2 - 2 G C,
//     G = 2 Ap^2 Ku (Ku / (Ku + Kl)) wn / (k'1 - wn br),  D0 = 4 xi_d / (3 pi li),
//     C = 32 mu / (rho di^2),
// with wn = 2 pi fn. Uses kr-independent fields of `params` (br, Ap, Ku, Kl, li, di, rho, mu,
// xi_d; Df ignored). Throws InvalidInput on no amplitudes, NumericalFailure when k'1 <= wn br
// (no hydraulic loss to measure).
LocalLossFit local_loss_coefficient(const MountParams& params, double fn_hz,
                                    std::span<const ResonanceLoss> losses);

// ---- Beyond the paper ----

struct CorrectedPistonArea {
  double Ap_m2 = 0;
  double model_mean_at_paper_Ap_n_per_m = 0;  // the model's band mean with the paper's Ap
  double bias_n_per_m = 0;  // that mean minus kr + Ap^2 Ku: what the paper's k_inf leaves in
  int iterations = 0;
};

// Ap such that the model's mean of k over the measured band points (same frequencies, same
// amplitude) equals the measured mean k_inf, all other parameters as in `params` (its Ap_m2 is
// the start, e.g. the paper's value). Solved by the secant method on the monotone band mean.
CorrectedPistonArea piston_area_matching_band_mean(const MountParams& params, double k_inf_n_per_m,
                                                   double amplitude_m,
                                                   std::span<const double> frequencies_hz);

// Ap^2 Ku and kr from the fixed points alone (docs/model.md): fp = fn sqrt(1 - kappa A/(2(kr + A)))
// and k at Q = kr + A, so A = 2 kq (1 - (fp/fq)^2) / kappa and kr = kq - A (exact for br = 0).
struct FixedPointAreaEstimate {
  double A_n_per_m = 0;  // Ap^2 Ku
  double kr_n_per_m = 0;
};
FixedPointAreaEstimate volume_stiffness_from_p_and_q(double fp_hz, double fq_hz, double kq_n_per_m,
                                                     double kappa = 1);

}  // namespace hem
