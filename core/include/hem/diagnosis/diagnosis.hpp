#pragma once
// Beyond the paper: what the paper's model gets wrong on a mount's measured dynamic stiffness,
// which physical effect of docs/effects.md causes it, the model extended with that effect, and the
// gain measured on data held out from the fit.
//
//  1. The paper's model is fitted to every point (started from the PIM) with the describing
//     function's own error taken out: the time-domain model's K* over the harmonic balance's,
//     at the fitted parameters, multiplies the frequency-domain model (twice, to converge).
//     What is left is analysed per property, amplitude and band, in numbers and in words.
//  2. Every effect is fitted as an extension, its parameters together with the base ones.
//  3. Each model is scored on held-out data: every amplitude and every frequency band (thirds
//     of the frequencies) left out in turn, fitted on the rest, predicted on it. A cause is
//     named only when its held-out chi-square falls significantly (against the noise), by
//     enough to matter (5 % of the RMS), and its BIC falls too; otherwise the cause is "none".
//     Where the leading effect leaves more than the noise, pairs are tried as well: it with
//     each other effect, and the next leaders with each other.

#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "hem/identification/model_fit.hpp"
#include "hem/measurement/measurement.hpp"
#include "hem/model/display_quantity.hpp"
#include "hem/model/params.hpp"

namespace hem {

struct DiagnosisInput {
  std::vector<FrfPoint> points;         // the mount (several amplitudes)
  PartialMountParams known;             // geometry and fluid; further keys are held fixed
  std::vector<FrfPoint> rubber_points;  // the main-rubber-only mount (may be empty)
  // The part each rubber point was measured on, when several rubber-only parts were (empty:
  // one part); see ModelFitData::rubber_parts.
  std::vector<std::size_t> rubber_parts;
};

struct DiagnosisOptions {
  // Effect ids to try (empty: every effect of docs/effects.md).
  std::vector<std::string> candidates;
  // Try pairs: the leading effect with each other one, and any two of the next pair_leaders - 1
  // that fit all data better than the paper's model (ModelScore::scored), fitted on all data; the
  // best pair_candidates of them by BIC are scored on the folds.
  bool pairs = true;
  int pair_leaders = 3;
  int pair_candidates = 2;
  // ... when the best single effect leaves a held-out RMS above this (in sigma).
  double pair_trigger_heldout_rms = 1.3;
  // Take the describing function's error out with the time-domain model (as described above).
  bool describing_function_correction = true;
  // A candidate is significant when its held-out chi-square is below the baseline's by more
  // than this many standard deviations of a chi-square of that many residuals (sqrt(2 N)), and
  // its BIC below the baseline's by more than bic_margin.
  double heldout_sigmas = 2;
  double bic_margin = 10;
  // ... and its held-out RMS below the baseline's by this factor at least: against a baseline
  // that is grossly wrong a negligible improvement is still significant (a drive-point mass at
  // a gain of 1.0003 against 138 sigma under a 300 us lag), and must name nothing.
  double min_heldout_gain = 1.05;
  // A cause is named only where its model explains at least this share of the baseline's
  // misfit beyond the noise, (R_b^2 - R_e^2) / (R_b^2 - 1) in held-out RMS R (a significant
  // effect that explains part of a larger misfit is a leading candidate of an "unexplained
  // misfit, not attributable", not a cause: in the nuisance study a lag at gain 1.25 against a
  // baseline 1066 sigma off was named before).
  double min_explained_share = 0.5;
  // An effect the held-out points cannot see (a lower-chamber compliance trades exactly
  // against kr, Ku and Ap) shows only as tension between the mount's rubber and the rubber
  // part (RubberPartComparison::tension_chi2). It is significant when it lowers that tension by
  // more than this (the chi-square of two degrees of freedom at 99.73 %, "3 sigma"), predicts
  // held-out data no worse than the noise allows, and lowers the BIC by bic_margin.
  double rubber_part_tension_chi2 = 11.8;
  // Progress for a caller that shows it: fraction done and the stage, for a person.
  std::function<void(double fraction, const std::string& stage)> progress;
  // The fits' options; the rubber part's kr and br are tied to the mount's by the default
  // part-to-part scatter (kDefaultRubberPartScatter), not set equal to them.
  // Where the part-to-part scatter of `fit` comes from, for the report: "hem's default",
  // "given", "estimated from 3 rubber parts".
  std::string part_scatter_origin = "hem's default";
  ModelFitOptions fit = [] {
    ModelFitOptions defaults;
    defaults.rubber_part_scatter = kDefaultRubberPartScatter;
    return defaults;
  }();
};

// One model (the paper's, or it extended by one or two effects) fitted and scored.
struct ModelScore {
  std::string effect;       // "baseline", an effect id, or "a+b" for a pair
  MountParams params;       // fitted on all data
  ModelFitResult fit;       // the all-data fit
  double heldout_rms = 0;   // RMS of held-out residuals over their uncertainties
  double heldout_chi2 = 0;  // their sum of squares
  int heldout_residuals = 0;
  std::vector<double> fold_chi2;    // held-out chi-square per fold (DiagnosisReport::fold_names)
  double bic = 0;                   // chi2 + free parameters x ln(residuals), all data
  double gain = 1;                  // baseline held-out RMS / this one's
  bool significant = false;         // by the rule of DiagnosisOptions
  bool scored = true;               // scored on the folds (not when its all-data BIC beats nothing)
  bool identifiable = true;         // its effect parameters were determined by the data
  std::optional<double> magnitude;  // the effect's size (single effects)
  std::string magnitude_name;
  DisplayQuantity magnitude_quantity;  // how it reads (EffectCandidate::magnitude_quantity)
  std::string note;                    // why not identifiable, or other remarks
  // A nuisance kept in the cause's model rather than in the baseline (fit on top of a leader).
  bool kept_with_cause = false;
  double seconds = 0;                            // time spent on this model
  std::vector<std::complex<double>> correction;  // describing-function correction used
};

// What the one-harmonic approximation itself costs at the fitted baseline: time domain vs
// harmonic balance.
struct DescribingFunctionCost {
  double max_rel = 0;  // largest |K_td / K_hb - 1|
  double rms_rel = 0;
  double at_frequency_hz = 0, at_amplitude_m = 0;
};

// One curve of the report's plots: a property of one amplitude, measured and the two models
// (SI, N/m), with residuals before (baseline) and after (extended) over the uncertainty.
struct DiagnosisSeries {
  std::string property;  // "k" or "k2"
  double amplitude_m = 0;
  std::vector<double> frequency_hz, measured, baseline, extended, uncertainty;
};

// A misfit of the baseline in one property, amplitude and band.
struct Finding {
  std::string property;  // "k" or "k2"
  double amplitude_m = 0;
  double lo_hz = 0, hi_hz = 0;
  double max_rel = 0;                     // largest (model - measured) / |K*| in the group, signed
  double rms_normalised = 0;              // RMS of (model - measured) / uncertainty
  std::optional<double> growth_exponent;  // |residual| ~ f^n where that describes it
  std::string text;
};

// A dwell far from the paper's model while the dwells beside it at its amplitude are not (a
// slipped grip, a record taken before it settled, a glitch): named, and kept out of every
// model's evidence (the rule is in docs/diagnosis.md).
struct ExcludedDwell {
  double amplitude_m = 0, frequency_hz = 0;
  double modulus_rel = 0;        // |K| measured over the fitted baseline's, less 1
  double loss_angle_deg = 0;     // measured less the baseline's
  double sigmas = 0;             // its residual: the RMS of its k and k' residuals, in sigma
  double neighbours_sigmas = 0;  // the median of its neighbours' residuals
  std::string text;              // "1 mm, 20 Hz: |K| 9.9 % below the model ...: excluded ..."
};

// The smallest size of an effect these data would have named: the effect injected into the
// fitted baseline's prediction at the data's own points and uncertainties, its misfit taken less
// what the baseline's parameters absorb (to first order), against the decision rule's
// thresholds (DiagnosisOptions). A Fisher-information estimate, checked by injections in rig
// data in the tests.
struct DetectionLimit {
  std::string effect;
  std::string magnitude_name;  // the candidate's measure of its size
  // The smallest size named, in magnitude_name's units; infinite where even 10 times the high
  // end of the realistic range would not be (the data cannot see the effect).
  double limit = 0;
  double realistic_low = 0, realistic_high = 0;  // the realistic range's ends, same units
  // The size falls as the effect grows (entrained air's V0): the limit is an upper one.
  bool decreasing = false;
  // No limit as one number (a decoupler's size is not one), but every realistic size is named.
  bool named_at_every_realistic_size = false;
  // How the size reads: its label, the unit of limit and realistic_low/high (unit_si), the
  // unit shown (EffectCandidate::magnitude_quantity).
  DisplayQuantity magnitude_quantity;
  // "drive_point_mass: mr above 0.29 g would have been named in these data (realistic
  // 10-100 g)": in display units, the range low to high.
  std::string text;
};

struct DiagnosisReport {
  std::string cause;                // an effect id, or "none"
  std::vector<std::string> causes;  // every effect named (two when a pair wins)
  std::vector<ModelScore> ranking;  // single effects, best held-out RMS first
  std::vector<ModelScore> pairs;    // pairs tried, best first
  // The nuisances tried on the baseline (docs/effects.md, kind nuisance); those `significant`
  // are part of `baseline` (and of every candidate), reported in `notes`, never the cause.
  std::vector<ModelScore> nuisances;
  ModelScore baseline;
  ModelScore extended;  // the named model (the baseline when the cause is none)
  double gain = 1;      // baseline held-out RMS / extended held-out RMS
  std::vector<Finding> findings;
  // The lone bad dwells found on the baseline and left out of the diagnosis, worst first.
  std::vector<ExcludedDwell> excluded_dwells;
  std::vector<std::string> notes;  // blind spots, the Q crossing's drift, and the like
  DescribingFunctionCost describing_function;
  std::vector<DiagnosisSeries> series;
  std::string summary;
  // The baseline's reduced chi-square against the central 99 % band of its degrees of freedom:
  // "within the noise" is said only inside it.
  double reduced_chi2_band_lo = 0, reduced_chi2_band_hi = 0;
  bool within_noise = false;
  std::vector<std::string> fold_names;  // what each fold held out
  // Per candidate effect, in catalogue order (lower-chamber compliance's is the rubber part's
  // note: it is seen through the part-to-part prior, not the mount's points).
  std::vector<DetectionLimit> detection_limits;
  // What this test plan cannot tell apart or see, each with the dwells that would (also in
  // `notes`).
  std::vector<std::string> plan_advice;
  double seconds = 0;
};

// The fitted size of a model's effect as a person reads it, "mr = 39.99 ± 0.05 g" (± where
// the size is one of the fitted parameters); empty without a magnitude.
std::string magnitude_text(const ModelScore& model);

// Throws InvalidInput on too few points or a missing geometry key, NotFound when the data have
// no fixed point Q to start from (one amplitude only).
DiagnosisReport diagnose(const DiagnosisInput& input, const DiagnosisOptions& options = {});

}  // namespace hem
