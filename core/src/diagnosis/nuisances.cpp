// The nuisances real data carry (rubber that softens with amplitude, ...): fitted on the
// baseline, kept in it where the data support them, reported apart from the causes.
#include "diagnosis_stages.hpp"
#include "hem/diagnosis/effect_candidates.hpp"
#include "hem/support/error.hpp"

namespace hem::diagnosis_stages {

std::vector<ModelScore> fit_nuisances(Problem& problem, const DiagnosisInput& input, Start& start,
                                      ModelScore& base) {
  const auto& options = *problem.options;
  const CandidateContext context = candidate_context(input);
  std::vector<ModelScore> found;
  for (const auto& nuisance : nuisance_candidates()) {
    const auto t = Clock::now();
    ModelScore model;
    model.effect = std::string(nuisance.id);
    model.magnitude_name = std::string(nuisance.magnitude_name);
    MountParams p = base.params;
    nuisance.add(p, context, 0);
    auto free = start.base_free;
    for (auto& f : nuisance.parameters(p))
      free.push_back(std::move(f));
    try {
      model.correction = base.correction;
      score(problem, model, p, free, &base);
      model.identifiable = effect_parameters_identified(model, start.base_free.size());
      model.magnitude = nuisance.magnitude(model.params);
    } catch (const Error& e) {
      model.identifiable = false;
      model.note = std::string("the fit failed: ") + e.what();
      model.params = base.params;
      take_heldout(model, base);
    }
    model.gain = model.heldout_rms > 0 ? base.heldout_rms / model.heldout_rms : 1.0;
    model.significant = model.identifiable && better_than(model, base, options);
    model.seconds = seconds_since(t);
    // Kept only where it alone brings the held-out RMS to about the noise: a nuisance that
    // explains part of a larger misfit may be the shadow of a cause (Table 3 ties amplitude to
    // band, so rubber that softens with amplitude looks like rubber that stiffens with
    // frequency); the causes are then scored without it.
    if (model.significant && !(model.heldout_rms <= options.pair_trigger_heldout_rms)) {
      model.significant = false;
      model.note = "not kept in the baseline: it leaves " + fixed(model.heldout_rms, 1) +
                   " sigma, more than the noise, which a cause may explain instead";
    }
    if (model.significant) {
      // The baseline from here on: the paper's model with the nuisance.
      ModelScore kept = model;
      kept.effect = "baseline";
      kept.seconds = base.seconds + model.seconds;
      base = std::move(kept);
      start.params = model.params;
      start.base_free = std::move(free);
    }
    found.push_back(std::move(model));
  }
  return found;
}

}  // namespace hem::diagnosis_stages
