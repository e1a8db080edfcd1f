// Every candidate effect: its starts on the baseline's parameters, the best of them scored,
// refitted with its own correction when it beats the baseline, and its identifiability.
#include <algorithm>
#include <mutex>
#include <numeric>
#include <optional>

#include "diagnosis_stages.hpp"
#include "hem/diagnosis/effect_candidates.hpp"
#include "hem/identification/pim.hpp"
#include "hem/support/error.hpp"
#include "hem/support/thread_pool.hpp"

namespace hem::diagnosis_stages {
namespace {

// The best start's fit and its free parameters.
struct BestStart {
  ModelFitResult fit;
  std::vector<FreeParameter> free;
};

// Every start is fitted (each on a core), the best kept; the first of equals, as in order.
std::optional<BestStart> best_start(const EffectCandidate& candidate,
                                    const CandidateContext& context, const DiagnosisInput& input,
                                    const DiagnosisOptions& options, const Start& start,
                                    const ModelScore& base) {
  struct Trial {
    std::optional<ModelFitResult> fit;
    std::vector<FreeParameter> free;
  };
  std::vector<Trial> starts(static_cast<std::size_t>(std::max(candidate.starts, 0)));
  parallel_for(starts.size(), [&](std::size_t variant) {
    MountParams p = base.params;
    // A base parameter the paper's model pushed to its floor (br under a lagging force
    // sensor) restarts from the PIM: in log units its gradient there is nil.
    if (p.br_ns_per_m < 1e-3 * start.params.br_ns_per_m) {
      p.br_ns_per_m = start.params.br_ns_per_m;
    }
    candidate.add(p, context, static_cast<int>(variant));
    auto all_free = with_parameters_of(start.base_free, candidate, p);
    try {
      ModelFitOptions start_options = options.fit;
      start_options.max_iterations = std::min(start_options.max_iterations, 25);
      starts[variant].fit =
          fit_model({input.points, base.correction, input.rubber_points, input.rubber_parts}, p,
                    all_free, start_options);
      starts[variant].free = std::move(all_free);
    } catch (const Error&) {
      // a start outside the model's valid range: the others decide
    }
  });
  std::optional<ModelFitResult> best;
  std::vector<FreeParameter> free = start.base_free;
  for (auto& s : starts) {
    if (s.fit && s.fit->summary.usable && (!best || s.fit->chi2 < best->chi2)) {
      best = std::move(s.fit);
      free = std::move(s.free);
    }
  }
  if (!best) return std::nullopt;
  return BestStart{std::move(*best), std::move(free)};
}

// One candidate fitted from its best start and scored against the baseline, into `model`.
void fit_candidate(Problem& problem, const DiagnosisInput& input, const Start& start,
                   const ModelScore& base, const CandidateContext& context, const std::string& id,
                   ModelScore& model) {
  const auto& options = *problem.options;
  const auto& candidate = effect_candidate(id);
  const auto t = Clock::now();
  model.effect = id;
  model.magnitude_name = std::string(candidate.magnitude_name);
  model.magnitude_quantity = candidate.magnitude_quantity;
  const auto best = best_start(candidate, context, input, options, start, base);
  if (!best) {
    model.note = "no start value could be fitted";
    model.identifiable = false;
    model.params = base.params;
    take_heldout(model, base);
    model.bic = base.bic;
    model.seconds = seconds_since(t);
    return;
  }
  const auto& free = best->free;
  try {
    // Scored first with the baseline's correction; a candidate that then beats the baseline
    // gets its own (the time-domain model with its effect) and is scored again, so that the
    // winner's gain is not the one-harmonic error of its effect. The others keep the first
    // score: the time domain is the dearest step (1.4 s for a decoupler on Table 3).
    model.correction = base.correction;
    score(problem, model, best->fit.params, free, &base);
    if (options.describing_function_correction && better_than(model, base, options)) {
      model.correction = describing_function_correction(model.params, input.points);
      const auto refit =
          fit_model({input.points, model.correction, input.rubber_points, input.rubber_parts},
                    model.params, free, options.fit);
      score(problem, model, refit.params, free);
    }
    model.identifiable = effect_parameters_identified(model, start.base_free.size());
    model.magnitude = candidate.magnitude(model.params);
    if (!model.identifiable) {
      std::string why =
          "its parameters cannot be told apart from the base parameters with these data";
      if (!candidate.needs_rubber_part.empty() && input.rubber_points.empty()) {
        why += " (" + std::string(candidate.needs_rubber_part) + ")";
      }
      model.note = model.note.empty() ? why : why + "; " + model.note;
    }
  } catch (const Error& e) {
    model.identifiable = false;
    model.note = std::string("the fit failed: ") + e.what();
    model.params = best->fit.params;
    take_heldout(model, base);
    model.bic = base.bic;
  }
  model.gain = model.heldout_rms > 0 ? base.heldout_rms / model.heldout_rms : 1.0;
  model.significant = model.identifiable && better_than(model, base, options);
  model.seconds = seconds_since(t);
}

}  // namespace

std::vector<ModelScore> fit_candidates(Problem& problem, const DiagnosisInput& input,
                                       const Start& start, const ModelScore& base,
                                       const std::vector<std::string>& ids, double total_steps,
                                       const Progress& progress) {
  const CandidateContext context = candidate_context(input.points);
  // The candidates are independent given the baseline: each on a core, into its own slot of
  // the ranking (the folds and the starts within a candidate take the idle cores). Progress
  // is reported as candidates start, one report at a time.
  std::mutex progress_mutex;
  std::size_t candidates_started = 0;
  std::vector<ModelScore> ranking(ids.size());
  // Started dearest first, so that the last to finish is a cheap one and the cores stay busy to
  // the end: the decoupler (a harmonic balance with the membrane's contact, 60 % of a hidden
  // mass's diagnosis), then the candidates with more start values. Only the order of work.
  std::vector<std::size_t> order(ids.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  const auto cost_rank = [&](std::size_t c) {
    const auto& candidate = effect_candidate(ids[c]);
    return std::pair(candidate.dear ? 0 : 1, -candidate.starts);
  };
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return cost_rank(a) < cost_rank(b); });
  parallel_for(ids.size(), [&](std::size_t k) {
    const std::size_t c = order[k];
    {
      const std::lock_guard lock(progress_mutex);
      ++candidates_started;
      progress(static_cast<double>(candidates_started) / total_steps,
               "fitting candidate " + ids[c] + " (" + std::to_string(candidates_started) + " of " +
                   std::to_string(ids.size()) + ")");
    }
    fit_candidate(problem, input, start, base, context, ids[c], ranking[c]);
  });
  std::stable_sort(ranking.begin(), ranking.end(), [](const ModelScore& a, const ModelScore& b) {
    if (a.significant != b.significant) return a.significant;
    return a.heldout_rms < b.heldout_rms;
  });
  return ranking;
}

}  // namespace hem::diagnosis_stages
