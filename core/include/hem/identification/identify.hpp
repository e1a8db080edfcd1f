#pragma once
// Identification of a mount's lumped parameters from measured dynamic stiffness: the paper's
// PIM (pim.hpp) wired from the fixed points of the data (fixed_points.hpp), the PIM corrected
// for the bias of its k_inf, and the global fit (global_fit.hpp) started from it. Several
// samples at once, as in the paper: inertia tracks of several lengths on the same rubber (Ku per
// track and their average), the rubber-only mount for kr and br, orifices whose Ku and Ap come
// from the tracks (or are given) so that their equivalent length is identified.

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "hem/identification/global_fit.hpp"
#include "hem/identification/model_fit.hpp"
#include "hem/identification/pim.hpp"
#include "hem/measurement/measurement.hpp"
#include "hem/model/params.hpp"

namespace hem {

// One sample (or configuration: both samples' points together) to identify.
struct IdentificationSample {
  std::string name;
  std::vector<FrfPoint> points;
  // Known geometry and fluid (Ai, di, rho, mu; li for an inertia track) and anything else known,
  // held fixed. With Ku and Ap known (or identified on inertia-track samples of the same call),
  // the sample is taken as an orifice: li is identified as its equivalent length.
  PartialMountParams known;
};

struct IdentifyOptions {
  // The band of the paper's k_inf (Section 2.4), at the smallest amplitude measured there.
  double high_band_lo_hz = 50;
  double high_band_hi_hz = 200;
  // The PIM's Ap from k_inf is said untrusted when fn is above high_band_lo_hz times this: the
  // band mean of k then holds the resonance (the tracks' fn of 16-27 Hz are below 0.7 x 50 Hz,
  // the orifices' 57 and 155 Hz are in the band).
  double high_band_min_clearance = 0.7;
  // Df (Eq. 47) from the amplitude curves whose frequency step at fn is at most this fraction
  // of fn (Case 1's 2 Hz at the tracks' 16-27 Hz, Case 2's 5 Hz at the orifices' 57-155 Hz), all
  // curves spanning fn if none is that fine.
  double df_max_grid_step_rel = 0.15;
  // Run the global fit after the PIM.
  bool global_fit = true;
  // The global fit's parameters become the best estimate only where the model describes the
  // data to within their noise (reduced chi-square at most this); otherwise the corrected PIM
  // stays the best estimate: on data of the time-domain rig the equivalent-linear model's own
  // error exceeds the noise and biases a fit of every point (fn of an orifice by > 1 Hz).
  double global_fit_max_reduced_chi2 = 3;
  // Take the describing function's error out of the global fit: the time-domain model's
  // periodic K* over the equivalent-linear one at the fitted parameters multiplies the model,
  // and the fit is repeated (this many passes; 0: the equivalent-linear model alone). On rig
  // data the error (up to 2.2 % near fn at 1 mm) is far above the noise and biases every
  // parameter.
  int time_domain_passes = 2;
  // How that periodic K* is found: by the multi-harmonic balance, or by the time-domain
  // shooting it is checked against (the same K* to 1e-4; the reference, 12-36x slower).
  CorrectionMethod correction_method = CorrectionMethod::multi_harmonic_balance;
  // Also free Kl in the global fit (the paper sets it to 0).
  bool fit_Kl = false;
  // Solver settings of the global fit; its `free` list is set per sample from what is known.
  GlobalFitOptions fit;
  // Checks on the rubber-only data.
  RubberOptions rubber;
};

// How a sample was identified.
enum class IdentificationRoute {
  inertia_track,  // li known: Ku from fq (Eq. 3), Ap from k_inf (Eq. 5)
  orifice,        // Ku and Ap known: li equivalent from fq (Section 2.4)
};

// A value with its standard uncertainty.
struct Estimate {
  double value = 0;
  double uncertainty = 0;
};

// The paper's PIM on one sample, step by step.
struct PimResult {
  Estimate fn_hz;          // = fq (Eq. 2)
  Estimate Ku_n_per_m5;    // Eq. (3) for a track; known for an orifice
  Estimate k_inf_n_per_m;  // measured mean of k over the high band (track route)
  double k_inf_amplitude_m = 0;
  Estimate Ap_m2;            // Eq. (5) for a track; known for an orifice
  Estimate li_equivalent_m;  // Section 2.4 for an orifice; the physical li for a track
  LocalLossFit Df;           // Eq. (47)
  MountParams params;        // the complete parameter set of this step
  // Why Ap (and so Df) of this step cannot be trusted, empty when they can: fn at or inside the
  // band k_inf is read from (an orifice taken as a track: its resonance lifts the band mean, Ap
  // and Df come out several times off). Ku and Ap from an identified track sample avoid it.
  std::string untrusted_reason;
};

// The PIM with Ap corrected for the bias of k_inf, and the P-Q cross-check.
struct CorrectedPimResult {
  Estimate Ap_m2;
  double k_inf_bias_n_per_m = 0;  // model band mean minus kr + Ap^2 Ku at the paper's Ap
  LocalLossFit Df;                // Eq. (47) again with the corrected Ap
  MountParams params;
  // From the fixed points P and Q alone (absent when P is not found).
  std::optional<FixedPointAreaEstimate> from_p_and_q;
  std::optional<double> Ap_m2_from_p_and_q;  // sqrt(A / Ku)
  std::optional<double> fp_hz;
};

struct SampleIdentification {
  std::string name;
  IdentificationRoute route = IdentificationRoute::inertia_track;
  // The fixed point Q used (the cluster of the most crossings).
  double fq_hz = 0, fq_uncertainty_hz = 0, kq_n_per_m = 0;
  // Where kr and br come from: "known", "rubber", "global_fit" (fitted to this sample, started
  // from the lowest-frequency k and the least k'/w), or "estimated from the sample" (no fit).
  std::string kr_source, br_source;
  double kr_uncertainty_n_per_m = 0, br_uncertainty_ns_per_m = 0;  // of the values used
  PimResult pim;
  CorrectedPimResult pim_corrected;
  std::optional<GlobalFitResult> global_fit;
  // Largest |K_time-domain / K_equivalent-linear - 1| over the points at the fit (0 without).
  double describing_function_max_rel = 0;
  MountParams best;         // the global fit where it describes the data, else the corrected PIM
  std::string best_source;  // "global_fit" or "pim_corrected"
};

struct IdentificationReport {
  std::optional<RubberProperties> rubber;
  std::vector<SampleIdentification> samples;
  std::optional<Estimate> Ku_average_n_per_m5;  // over the inertia-track samples (Section 2.3)
  std::optional<Estimate> Ap_average_m2;        // likewise, corrected Ap
};

// Points measured more than once at the same (amplitude, frequency), e.g. the two samples of a
// configuration, replaced by their mean (uncertainties combined as of a mean); order kept.
std::vector<FrfPoint> average_repeated_points(std::span<const FrfPoint> points);

// Identifies every sample; the inertia-track samples first, so that orifice samples without
// Ku and Ap take their average. `rubber_points` (may be empty) give kr and br. Throws
// InvalidInput naming a missing geometry key, NotFound when a sample has no fixed point Q (one
// amplitude only, or curves that do not cross), InvalidInput when the rubber data show a fluid
// resonance.
IdentificationReport identify(std::span<const IdentificationSample> samples,
                              std::span<const FrfPoint> rubber_points,
                              const IdentifyOptions& options = {});

// The paper's way for an orifice (Section 2.4): Ku and Ap from identified inertia-track samples
// of the same rubber and chamber (the average of their PIM Ku and corrected Ap: the paper's
// 38.6 GN/m^5 is the average of its three tracks), then the orifice's equivalent length, Df and
// the rest; the orifice's own li (its physical length) is not held. `sample` keeps a Ku or Ap it
// knows. The report holds the tracks first, the sample last. Throws InvalidInput on no track or
// a track without li_m.
IdentificationReport identify_with_track(std::span<const IdentificationSample> tracks,
                                         IdentificationSample sample,
                                         std::span<const FrfPoint> rubber_points,
                                         const IdentifyOptions& options = {});

}  // namespace hem
