// The stages of diagnose(), shared by their files (internal to hem_core): how a model is scored
// on held-out folds; the start from the paper's method and the baseline; every candidate; the
// pairs; the decision; the report's text. diagnosis.cpp calls them in this order.
#pragma once

#include <chrono>
#include <complex>
#include <cstddef>
#include <functional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "hem/diagnosis/diagnosis.hpp"
#include "hem/diagnosis/effect_candidates.hpp"
#include "hem/identification/model_fit.hpp"

namespace hem::diagnosis_stages {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point start);

// value with `digits` significant digits (display_number: no exponent for ordinary sizes) or
// decimals (%f), for the report's sentences.
std::string general(double value, int digits);
std::string fixed(double value, int digits);

// The caller's progress report (fraction done, what is being done).
using Progress = std::function<void(double fraction, const std::string& stage)>;

// ---- Scoring (scoring.cpp) ----

// One held-out fold: the points fitted and the points predicted.
struct Fold {
  std::string name;
  std::vector<std::size_t> train, held;
  bool used = true;  // false when, without its points, the paper's model is not determined
};

// Frequency bands for folds and findings: `count` blocks of consecutive distinct frequencies.
// Six, not three: without a third of the band the base parameters themselves are not
// determined (without 2-35 Hz nothing fixes Df), and every extension then "wins" that fold by
// lending the base model a freedom, which is no evidence of its physics.
std::vector<std::pair<double, double>> frequency_bands(std::span<const FrfPoint> points,
                                                       std::size_t count);
// One fold per amplitude and one per band (when there are several), each with more than ten
// points left to fit.
std::vector<Fold> make_folds(std::span<const FrfPoint> points,
                             const std::vector<std::pair<double, double>>& bands);

// The context every model is fitted in.
struct Problem {
  std::span<const FrfPoint> points;  // folds are decided by the baseline, the first scored
  std::span<const FrfPoint> rubber;
  std::span<const std::size_t> rubber_parts;  // DiagnosisInput::rubber_parts
  std::vector<Fold> folds;
  const DiagnosisOptions* options;
};

// The Bayesian information criterion of a fit with `free_count` free parameters.
double bic_of(const ModelFitResult& fit, std::size_t free_count);

// A model that was not scored (or could not be fitted) carries `from`'s held-out numbers, so
// that its gain is 1 and it ranks with it.
void take_heldout(ModelScore& model, const ModelScore& from);

// Fits `model` on all data, then scores it on every fold. The folds are the dearest part (a
// refit each); a model whose all-data BIC is not below `rival`'s by the margin cannot be
// significant against it, so it is not scored on them and keeps the rival's held-out numbers
// (gain 1) with a note: an entrained-air fit under a hidden mass took 4.4 s for nothing.
void score(Problem& problem, ModelScore& model, const MountParams& start,
           const std::vector<FreeParameter>& free, const ModelScore* rival = nullptr);

// The paper's parameters not given as known (and li for an orifice), free in every fit.
std::vector<FreeParameter> base_free_parameters(const PartialMountParams& known,
                                                const MountParams& start, bool orifice);

// `free` and then the parameters of `effect` (present in `params`).
std::vector<FreeParameter> with_parameters_of(std::vector<FreeParameter> free,
                                              const EffectCandidate& effect,
                                              const MountParams& params);

// Whether `a` explains the data significantly better than `b`: its BIC lower by the margin, and
// either its held-out chi-square and RMS lower (the minimum gain of the options) or, no worse
// on held-out points, the tension with the rubber part lower (rubber_part_tension_chi2).
bool better_than(const ModelScore& a, const ModelScore& b, const DiagnosisOptions& options);

// RubberPartComparison::tension_chi2 of the model's all-data fit (0 without a rubber part).
double rubber_part_tension(const ModelScore& model);

// Whether the effect's own parameters were determined by the data: the covariance of the
// parameters inside their bounds exists, and one of the effect's parameters at least is inside
// them. One held by its bound is set by the bound, not left undetermined (a membrane's damping
// at its floor); an effect held entirely by its bounds is no effect (a lag at 0).
bool effect_parameters_identified(const ModelScore& model, std::size_t base_count);

// ---- The start and the baseline (start_and_baseline.cpp) ----

// The candidates' ids (the whole catalogue when the options name none), after checking the
// input's size and every id; throws InvalidInput otherwise.
std::vector<std::string> checked_candidate_ids(const DiagnosisInput& input,
                                               const DiagnosisOptions& options);

// Where every fit starts: the paper's method (corrected PIM), and the base parameters it frees.
struct Start {
  MountParams params;
  std::vector<FreeParameter> base_free;
  std::string note;  // why the start is not the paper's method as printed; empty when it is
};
Start start_from_paper_method(const DiagnosisInput& input);

// The paper's model fitted with the describing function's error taken out (twice, to converge),
// then scored; decides which folds are used.
void fit_baseline(Problem& problem, const DiagnosisInput& input, const Start& start,
                  ModelScore& base);
// ---- Lone bad dwells (lone_dwells.cpp) ----

struct LoneDwell : ExcludedDwell {
  std::size_t index = 0;  // in the points searched
};
// The lone outliers among `points` against the baseline's prediction there, worst first, each
// with its text.
std::vector<LoneDwell> lone_dwells(std::span<const FrfPoint> points,
                                   std::span<const std::complex<double>> predicted,
                                   double fallback);
// The excluded dwells' numbers and texts measured again against the final baseline (fitted
// without them; its prediction at the kept points and at theirs), their neighbours among the
// kept points.
void measure_against_final(std::vector<ExcludedDwell>& excluded,
                           std::span<const FrfPoint> excluded_points,
                           std::span<const FrfPoint> kept,
                           std::span<const std::complex<double>> kept_predicted,
                           std::span<const std::complex<double>> excluded_predicted,
                           double fallback);
// `points` without the lone dwells (their order kept).
std::vector<FrfPoint> without_dwells(std::span<const FrfPoint> points,
                                     std::span<const LoneDwell> lone);

// A note for every fold the baseline left unused.
void note_unused_folds(const Problem& problem, std::vector<std::string>& notes);
// What the one-harmonic approximation costs at the fitted baseline.
DescribingFunctionCost describing_function_cost(const ModelScore& base,
                                                std::span<const FrfPoint> points);

// ---- The nuisances (nuisances.cpp) ----

// Every nuisance (nuisance_candidates) fitted on the baseline and scored against it; one that
// predicts held-out data significantly better (better_than) and alone brings the held-out RMS
// to about the noise (pair_trigger_heldout_rms) is kept: it becomes part of the
// baseline (`base`, and `start`'s parameters and free parameters, so that every candidate
// fits it too) and is reported apart, never as the cause. Returns each nuisance's score,
// `significant` where kept.
std::vector<ModelScore> fit_nuisances(Problem& problem, const DiagnosisInput& input, Start& start,
                                      ModelScore& base);

// When the leading candidate is significant: each nuisance the baseline did not keep, fitted on
// top of the leader's model and kept in it where it predicts held-out data significantly better
// than the leader alone (a drift through the test under a hidden mass: the misfit was too large
// for the nuisance alone; the leader's model leaves it). The leader's gain stays its own, its
// held-out numbers are those with the nuisance, so that a pair is tried only where the two
// leave more than the noise.
void fit_nuisances_on_leader(Problem& problem, const DiagnosisInput& input, const Start& start,
                             ModelScore& leader, std::vector<ModelScore>& nuisances);

// ---- Detection limits (detection_limits.cpp) ----

// DiagnosisReport::detection_limits for the fitted baseline `base` and its free parameters.
std::vector<DetectionLimit> detection_limits(const DiagnosisInput& input, const ModelScore& base,
                                             const std::vector<FreeParameter>& base_free,
                                             const DiagnosisOptions& options);

// ---- Advice on the test plan (plan_advice.cpp) ----

// What this plan cannot tell apart or see, and the dwells that would: amplitudes that share no
// band (softening with amplitude against stiffening with frequency), no repeated dwell (a drift
// seen only through the model), effects whose detection limit is beyond their realistic range,
// no rubber part (the lower chamber). After the detection limits and the nuisances.
std::vector<std::string> plan_advice(const DiagnosisInput& input, const DiagnosisReport& report);

// ---- The candidates (candidates.cpp) ----

// Every candidate effect fitted on the baseline's parameters and scored, ranked: significant
// first, then by held-out RMS. Progress reports the candidates as they start.
std::vector<ModelScore> fit_candidates(Problem& problem, const DiagnosisInput& input,
                                       const Start& start, const ModelScore& base,
                                       const std::vector<std::string>& ids, double total_steps,
                                       const Progress& progress);

// ---- The pairs (pairs.cpp) ----

// The leading effect, when pairs are to be tried: significant alone, and leaving more than the
// noise; nullptr otherwise.
const ModelScore* pair_leader(const std::vector<ModelScore>& ranking,
                              const DiagnosisOptions& options);
// Pairs of effects fitted and scored, best held-out RMS first.
std::vector<ModelScore> fit_pairs(Problem& problem, const DiagnosisInput& input, const Start& start,
                                  const ModelScore& base, const ModelScore& leader,
                                  const std::vector<ModelScore>& ranking);

// ---- The decision (decision.cpp) ----

// The cause (or causes) named, the extended model and its gain; a pair that wins puts its two
// effects first in the ranking.
void decide(DiagnosisReport& report, const DiagnosisOptions& options);

// ---- The report's text (report_text.cpp) ----

// The findings, the notes of the Q crossing and of unidentifiable candidates, the series and
// the summary.
void write_report(DiagnosisReport& report, const DiagnosisInput& input,
                  const DiagnosisOptions& options);

}  // namespace hem::diagnosis_stages
