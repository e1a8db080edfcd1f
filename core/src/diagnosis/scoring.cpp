// How a model is scored: fitted on all data, then on every held-out fold, by chi-square and BIC.
#include <algorithm>
#include <cmath>
#include <set>

#include "diagnosis_stages.hpp"
#include "hem/identification/pim.hpp"
#include "hem/support/error.hpp"
#include "hem/support/thread_pool.hpp"
#include "hem/support/units.hpp"

namespace hem::diagnosis_stages {
namespace {

// The model a candidate was compared with, named so that a reader knows which: "the paper's
// model", "the paper's model with test_drift" (the nuisances kept in the baseline), "the paper's
// model with drive_point_mass".
std::string compared_model_name(const ModelScore& rival) {
  std::string name = "the paper's model";
  std::vector<std::string> parts;
  for (const auto id : rival.params.effects.active_ids())
    parts.emplace_back(id);
  for (std::size_t i = 0; i < parts.size(); ++i)
    name += (i ? " and " : " with ") + parts[i];
  return name;
}

template <class T>
std::vector<T> subset(std::span<const T> all, const std::vector<std::size_t>& indices) {
  std::vector<T> out;
  out.reserve(indices.size());
  for (const auto i : indices)
    out.push_back(all[i]);
  return out;
}

// Chi-square of predictions against points.
double chi_square(std::span<const FrfPoint> points, std::span<const std::complex<double>> predicted,
                  double fallback) {
  double sum = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto [sk, sk2] = point_uncertainties(points[i], fallback);
    const auto d = predicted[i] - points[i].stiffness_n_per_m;
    sum += (d.real() / sk) * (d.real() / sk) + (d.imag() / sk2) * (d.imag() / sk2);
  }
  return sum;
}

// Whether a fold's fit determines the base parameters: none of its uncertainties more than 10
// times the all-data one. A fold without the band around fn leaves Df free, say; scoring on it
// would measure the extrapolation of an undetermined parameter, not the model.
bool fold_determines(const ModelFitResult& fold, const ModelFitResult& all) {
  if (!fold.summary.usable || !fold.summary.covariance_ok) return false;
  for (std::size_t i = 0; i < all.uncertainties.size(); ++i) {
    if (!std::isfinite(all.uncertainties[i])) continue;  // held by a bound on all data
    if (std::isnan(fold.uncertainties[i])) continue;     // held by a bound in the fold
    if (!(fold.uncertainties[i] <= 10 * all.uncertainties[i])) return false;
  }
  return true;
}

// One fold's score: the chi-square of its held-out points and how many residuals it has.
struct FoldScore {
  bool scored = false;
  double chi2 = std::nan("");
  int residuals = 0;
  std::string note;
};

// `model` (fitted on all data) refitted without the fold and scored on it. The baseline's
// scoring decides whether the fold is used.
FoldScore score_fold(const Problem& problem, Fold& fold, const ModelScore& model,
                     const std::vector<FreeParameter>& free) {
  const auto& options = *problem.options;
  const double fallback = options.fit.fallback_relative_uncertainty;
  FoldScore out;
  const auto train = subset(problem.points, fold.train);
  const auto held = subset(problem.points, fold.held);
  std::vector<std::complex<double>> train_c, held_c;
  if (!model.correction.empty()) {
    train_c = subset(std::span<const std::complex<double>>(model.correction), fold.train);
    held_c = subset(std::span<const std::complex<double>>(model.correction), fold.held);
  }
  const ModelFitData data{train, train_c, problem.rubber, problem.rubber_parts};
  // From the all-data optimum a fold's optimum is a short walk away.
  ModelFitOptions fold_options = options.fit;
  fold_options.max_iterations = std::min(fold_options.max_iterations, 12);
  try {
    const auto fit = fit_model(data, model.params, free, fold_options);
    if (!fit.summary.usable) {
      throw NumericalFailure("no usable solution (" + fit.summary.termination + ")");
    }
    if (model.effect == "baseline" && !fold_determines(fit, model.fit)) {
      // Decided once, on the baseline, and then the same folds score every model.
      fold.used = false;
      return out;
    }
    out.chi2 = chi_square(held, predict(fit.params, held, held_c), fallback);
  } catch (const NumericalFailure& e) {
    // The refit without the fold, or its prediction, failed numerically (a membrane that
    // bottoms where the harmonic balance does not converge): the fold is predicted by the
    // all-data fit instead, which is kinder to the model, and the note says so.
    out.chi2 = chi_square(held, predict(model.params, held, held_c), fallback);
    out.note = "fold '" + fold.name +
               "' scored with the all-data fit (its refit failed: " + e.what() + ")";
  }
  out.residuals = 2 * static_cast<int>(held.size());
  out.scored = true;
  return out;
}

// The held-out numbers of `model` (fitted on all data) from every used fold.
void score_on_folds(Problem& problem, ModelScore& model, const std::vector<FreeParameter>& free) {
  // The folds are independent refits: each on a core, into its own slot, summed in fold order
  // afterwards (the same sum for any number of threads).
  std::vector<FoldScore> scores(problem.folds.size());
  parallel_for(problem.folds.size(), [&](std::size_t k) {
    auto& fold = problem.folds[k];
    if (fold.used) scores[k] = score_fold(problem, fold, model, free);
  });
  model.heldout_chi2 = 0;
  model.heldout_residuals = 0;
  model.fold_chi2.clear();
  for (const auto& fold : scores) {
    model.fold_chi2.push_back(fold.chi2);
    if (!fold.scored) continue;
    model.heldout_chi2 += fold.chi2;
    model.heldout_residuals += fold.residuals;
    if (!fold.note.empty()) model.note += (model.note.empty() ? "" : "; ") + fold.note;
  }
  model.heldout_rms =
      model.heldout_residuals > 0 ? std::sqrt(model.heldout_chi2 / model.heldout_residuals) : 0;
}

}  // namespace

std::vector<std::pair<double, double>> frequency_bands(std::span<const FrfPoint> points,
                                                       std::size_t count) {
  std::set<double> distinct;
  for (const auto& p : points)
    distinct.insert(p.frequency_hz);
  const std::vector<double> f(distinct.begin(), distinct.end());
  const std::size_t n = f.size();
  if (n < 2 * count) return {{0, 1e300}};
  std::vector<std::pair<double, double>> bands;
  for (std::size_t b = 0; b < count; ++b) {
    const double lo = b == 0 ? 0.0 : 0.5 * (f[b * n / count - 1] + f[b * n / count]);
    const double hi =
        b + 1 == count ? 1e300 : 0.5 * (f[(b + 1) * n / count - 1] + f[(b + 1) * n / count]);
    bands.emplace_back(lo, hi);
  }
  return bands;
}

std::vector<Fold> make_folds(std::span<const FrfPoint> points,
                             const std::vector<std::pair<double, double>>& bands) {
  std::vector<Fold> folds;
  const auto add = [&](std::string name, auto held_out) {
    Fold fold{std::move(name), {}, {}};
    for (std::size_t i = 0; i < points.size(); ++i)
      (held_out(points[i]) ? fold.held : fold.train).push_back(i);
    if (!fold.held.empty() && fold.train.size() > 10) folds.push_back(std::move(fold));
  };
  for (const double a : distinct_amplitudes(points)) {
    add("amplitude " + general(units::m_to_mm(a), 3) + " mm",
        [a](const FrfPoint& p) { return p.amplitude_m == a; });
  }
  if (bands.size() > 1) {
    for (const auto& [lo, hi] : bands) {
      // The first band starts at 0, the last has no end: "band below 19 Hz", "band from 152.5 Hz".
      const std::string name = lo <= 0 ? "band below " + general(hi, 4) + " Hz"
                               : hi >= 1e300
                                   ? "band from " + general(lo, 4) + " Hz"
                                   : "band " + general(lo, 4) + "-" + general(hi, 4) + " Hz";
      add(name, [lo = lo, hi = hi](const FrfPoint& p) {
        return p.frequency_hz >= lo && p.frequency_hz < hi;
      });
    }
  }
  return folds;
}

double bic_of(const ModelFitResult& fit, std::size_t free_count) {
  return fit.chi2 + static_cast<double>(free_count) * std::log(fit.residuals);
}

void take_heldout(ModelScore& model, const ModelScore& from) {
  model.heldout_rms = from.heldout_rms;
  model.heldout_chi2 = from.heldout_chi2;
  model.heldout_residuals = from.heldout_residuals;
}

void score(Problem& problem, ModelScore& model, const MountParams& start,
           const std::vector<FreeParameter>& free, const ModelScore* rival) {
  const auto& options = *problem.options;
  ModelFitData all{problem.points, model.correction, problem.rubber, problem.rubber_parts};
  model.note.clear();  // of a previous scoring (before the model's own correction)
  model.fit = fit_model(all, start, free, options.fit);
  // A fit with no accepted point is no model: the caller (candidate or pair) catches this as
  // it catches a model that cannot be evaluated.
  if (!model.fit.summary.usable) {
    throw NumericalFailure("the fit found no usable solution (" + model.fit.summary.termination +
                           ": " + model.fit.summary.message + ")");
  }
  model.params = model.fit.params;
  model.bic = bic_of(model.fit, free.size());
  model.scored = !rival || rival->bic - model.bic > options.bic_margin;
  if (!model.fit.summary.converged) {
    model.note = "its fit stopped after " + std::to_string(model.fit.summary.iterations) +
                 " iterations before converging (" + model.fit.summary.termination + ")";
  }
  if (!model.scored) {
    take_heldout(model, *rival);
    model.fold_chi2 = rival->fold_chi2;
    // A model that contains its rival fits at least as well at its best: worse by more than
    // its own parameters' BIC cost means its fit ended in a poorer minimum, not that the effect
    // is refuted.
    const bool poorer_minimum = model.fit.chi2 > rival->fit.chi2 + options.bic_margin;
    model.note +=
        std::string(model.note.empty() ? "" : "; ") +
        "not scored on held-out data: on all data it fits no better than " +
        compared_model_name(*rival) + " (BIC " + (model.bic >= rival->bic ? "+" : "") +
        std::to_string(static_cast<long long>(std::lround(model.bic - rival->bic))) +
        (poorer_minimum ? "; its fit ended in a poorer minimum than the model it extends" : "") +
        ")";
    return;
  }
  score_on_folds(problem, model, free);
}

std::vector<FreeParameter> base_free_parameters(const PartialMountParams& known,
                                                const MountParams& start, bool orifice) {
  std::vector<FreeParameter> free;
  for (const auto* key : {"kr_n_per_m", "br_ns_per_m", "Ap_m2", "Ku_n_per_m5", "Df"}) {
    if (!field_by_key(known, key)) free.push_back(base_parameter(key, start));
  }
  if (orifice) free.push_back(base_parameter("li_m", start));
  return free;
}

std::vector<FreeParameter> with_parameters_of(std::vector<FreeParameter> free,
                                              const EffectCandidate& effect,
                                              const MountParams& params) {
  for (auto& f : effect.parameters(params))
    free.push_back(std::move(f));
  return free;
}

double rubber_part_tension(const ModelScore& model) {
  return model.fit.rubber_part ? model.fit.rubber_part->tension_chi2 : 0.0;
}

bool better_than(const ModelScore& a, const ModelScore& b, const DiagnosisOptions& options) {
  const double threshold = options.heldout_sigmas * std::sqrt(2.0 * b.heldout_residuals);
  if (!(b.bic - a.bic > options.bic_margin)) return false;
  const bool on_heldout_points = b.heldout_chi2 - a.heldout_chi2 > threshold &&
                                 a.heldout_rms * options.min_heldout_gain < b.heldout_rms;
  // The rubber part's evidence, for what the mount's points alone cannot tell apart.
  const bool on_rubber_part =
      rubber_part_tension(b) - rubber_part_tension(a) > options.rubber_part_tension_chi2 &&
      a.heldout_chi2 - b.heldout_chi2 < threshold;
  return on_heldout_points || on_rubber_part;
}

bool effect_parameters_identified(const ModelScore& model, std::size_t base_count) {
  if (!model.fit.summary.usable || !model.fit.summary.covariance_ok) return false;
  for (std::size_t i = base_count; i < model.fit.values.size(); ++i) {
    if (std::isfinite(model.fit.uncertainties[i])) return true;
  }
  return false;
}

}  // namespace hem::diagnosis_stages
