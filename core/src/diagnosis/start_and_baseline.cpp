// The diagnosis's start: the checks, the paper's method (corrected PIM) and the baseline fitted
// with the describing function's error taken out.
#include <algorithm>
#include <cmath>
#include <optional>

#include "diagnosis_stages.hpp"
#include "hem/diagnosis/effect_candidates.hpp"
#include "hem/identification/identify.hpp"
#include "hem/identification/pim.hpp"
#include "hem/support/error.hpp"
#include "hem/support/units.hpp"

namespace hem::diagnosis_stages {

std::vector<std::string> checked_candidate_ids(const DiagnosisInput& input,
                                               const DiagnosisOptions& options) {
  if (input.points.size() < 12) {
    throw InvalidInput("diagnose: " + std::to_string(input.points.size()) +
                       " points; at least 12 (several amplitudes) are needed");
  }
  std::vector<std::string> ids = options.candidates;
  if (ids.empty()) {
    for (const auto& c : effect_candidates())
      ids.emplace_back(c.id);
  }
  for (const auto& id : ids)
    (void)effect_candidate(id);  // throws on an unknown id
  return ids;
}

Start start_from_paper_method(const DiagnosisInput& input) {
  Start start;
  IdentificationSample sample{"diagnosed", input.points, input.known};
  IdentifyOptions identify_options;
  identify_options.global_fit = false;
  std::optional<IdentificationReport> identified;
  try {
    identified = identify(std::span(&sample, 1), input.rubber_points, identify_options);
  } catch (const NumericalFailure& e) {
    // The paper's k_inf (the 50-200 Hz mean) fails where something else shapes the high band (a
    // decoupler's dip and peak): start from the band below it instead; the fit does the rest.
    identify_options.high_band_lo_hz = 30;
    identify_options.high_band_hi_hz = 90;
    start.note = std::string("The paper's method failed on these data (") + e.what() +
                 "); the fit started from k_inf as the 30-90 Hz mean instead";
    try {
      identified = identify(std::span(&sample, 1), input.rubber_points, identify_options);
    } catch (const NumericalFailure& df) {
      // Eq. (47) has no Df where k' at fn holds more loss than the track's (a decoupler's
      // membrane): the fit starts from a typical Df and finds its own (Df stays free).
      sample.known.Df = 1;
      identified = identify(std::span(&sample, 1), input.rubber_points, identify_options);
      start.note += std::string(", and from Df = 1 (") + df.what() + ")";
    }
    start.note += ".";
  }
  const auto& sample_id = identified->samples.front();
  start.params = sample_id.best;
  // The fit works in log units, bounded to 1e-6..1e6 times the start: a PIM value at or near
  // zero (br where a lagging force sensor makes k' small; the PIM floors it at 1e-6) starts it
  // from a typical value instead - a rubber loss factor of 0.1 at 50 Hz - or the bound would
  // hold br below its truth (br <= 1 N s/m under a 300 us lag: tau fitted at half its value).
  MountParams& p = start.params;
  const double br_typical = 0.1 * p.kr_n_per_m / (2 * units::kPi * 50);
  if (!(p.br_ns_per_m > 1e-2 * br_typical)) p.br_ns_per_m = br_typical;
  if (!(p.Df > 1e-3)) p.Df = 1;
  const bool orifice = sample_id.route == IdentificationRoute::orifice;
  start.base_free = base_free_parameters(input.known, p, orifice);
  return start;
}

namespace {

// A start that does not lean on the fixed points: fn from the peak of k' at the smallest
// amplitude that reaches below 20 Hz, k_inf as the mean k above 50 Hz at the smallest
// amplitude, then Ku = (2 pi fn)^2 rho li / Ai and Ap = sqrt((k_inf - kr) / Ku), Df 2. Where the
// fixed points mislead the paper's method (entrained air and a drift through the test put Q at
// 6.5 Hz for 13.8 and Df at 207), its fit ended with no fluid at all (Ap at 1e-6 of its start,
// reduced chi-square 6.6e5).
std::optional<MountParams> start_from_the_curves(std::span<const FrfPoint> points,
                                                 const MountParams& paper) {
  std::optional<double> low_amplitude, high_band_amplitude;
  for (const auto& p : points) {
    if (p.frequency_hz < 20 && (!low_amplitude || p.amplitude_m < *low_amplitude))
      low_amplitude = p.amplitude_m;
    if (p.frequency_hz > 50 && (!high_band_amplitude || p.amplitude_m < *high_band_amplitude))
      high_band_amplitude = p.amplitude_m;
  }
  if (!low_amplitude || !high_band_amplitude) return std::nullopt;
  double peak = -1, fn = 0, sum = 0;
  int count = 0;
  for (const auto& p : points) {
    if (p.amplitude_m == *low_amplitude && p.stiffness_n_per_m.imag() > peak) {
      peak = p.stiffness_n_per_m.imag();
      fn = p.frequency_hz;
    }
    if (p.amplitude_m == *high_band_amplitude && p.frequency_hz > 50) {
      sum += p.stiffness_n_per_m.real();
      ++count;
    }
  }
  const double k_inf = sum / count;
  MountParams q = paper;
  q.Ku_n_per_m5 = std::pow(2 * units::kPi * fn, 2) * q.rho_kg_per_m3 * q.li_m / q.Ai_m2;
  if (!(k_inf > q.kr_n_per_m) || !(q.Ku_n_per_m5 > 0)) return std::nullopt;
  q.Ap_m2 = std::sqrt((k_inf - q.kr_n_per_m) / q.Ku_n_per_m5);
  q.Df = 2;
  return q;
}

// A fit this far from the data (reduced chi-square) is a start in the wrong basin, not a model
// that misses an effect: a hidden 40 g mass leaves 5500, a broken start 6.6e5.
constexpr double kWrongBasinReducedChi2 = 2e4;

}  // namespace

void fit_baseline(Problem& problem, const DiagnosisInput& input, const Start& start,
                  ModelScore& base) {
  const auto& options = *problem.options;
  const auto t0 = Clock::now();
  base.effect = "baseline";
  {
    const auto usable = [](ModelFitResult fit) {
      if (!fit.summary.usable) {
        throw NumericalFailure("the paper's model could not be fitted to these data (" +
                               fit.summary.termination + ": " + fit.summary.message + ")");
      }
      return fit;
    };
    const ModelFitData all{input.points, {}, input.rubber_points, input.rubber_parts};
    ModelFitResult first = usable(fit_model(all, start.params, start.base_free, options.fit));
    if (first.reduced_chi2 > kWrongBasinReducedChi2) {
      if (const auto other = start_from_the_curves(input.points, start.params)) {
        try {
          ModelFitResult second = fit_model(all, *other, start.base_free, options.fit);
          if (second.summary.usable && second.chi2 < first.chi2) first = std::move(second);
        } catch (const Error&) {
          // the paper's start stays
        }
      }
    }
    MountParams p = first.params;
    if (options.describing_function_correction) {
      for (int pass = 0; pass < 2; ++pass) {
        base.correction = describing_function_correction(p, input.points);
        p = usable(
                fit_model({input.points, base.correction, input.rubber_points, input.rubber_parts},
                          p, start.base_free, options.fit))
                .params;
      }
    }
    score(problem, base, p, start.base_free);
  }
  base.seconds = seconds_since(t0);
}

void note_unused_folds(const Problem& problem, std::vector<std::string>& notes) {
  for (const auto& fold : problem.folds) {
    if (!fold.used) {
      notes.push_back("Fold '" + fold.name +
                      "' is not scored: without its points the paper's model is not "
                      "determined (a parameter's uncertainty grows more than tenfold).");
    }
  }
}

DescribingFunctionCost describing_function_cost(const ModelScore& base,
                                                std::span<const FrfPoint> points) {
  DescribingFunctionCost cost;
  for (std::size_t i = 0; i < base.correction.size(); ++i) {
    const double d = std::abs(base.correction[i] - 1.0);
    cost.rms_rel += d * d;
    if (d > cost.max_rel) {
      cost.max_rel = d;
      cost.at_frequency_hz = points[i].frequency_hz;
      cost.at_amplitude_m = points[i].amplitude_m;
    }
  }
  if (!base.correction.empty()) cost.rms_rel = std::sqrt(cost.rms_rel / base.correction.size());
  return cost;
}

}  // namespace hem::diagnosis_stages
