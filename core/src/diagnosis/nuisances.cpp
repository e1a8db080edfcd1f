// The nuisances real data carry (rubber that softens with amplitude, ...): fitted on the
// baseline, kept in it where the data support them, reported apart from the causes.
#include "diagnosis_stages.hpp"
#include "hem/diagnosis/effect_candidates.hpp"
#include "hem/support/error.hpp"

namespace hem::diagnosis_stages {

namespace {

// `on`'s model with `nuisance` added, fitted with `free` and the nuisance's parameters
// (returned in `free`) and scored against `on`. Throws where the fit fails.
ModelScore with_nuisance(Problem& problem, const EffectCandidate& nuisance,
                         const CandidateContext& context, const ModelScore& on,
                         std::vector<FreeParameter>& free) {
  ModelScore model;
  MountParams p = on.params;
  nuisance.add(p, context, 0);
  free = with_parameters_of(std::move(free), nuisance, p);
  model.correction = on.correction;
  score(problem, model, p, free, &on);
  return model;
}

}  // namespace

std::vector<ModelScore> fit_nuisances(Problem& problem, const DiagnosisInput& input, Start& start,
                                      ModelScore& base) {
  const auto& options = *problem.options;
  const CandidateContext context = candidate_context(input.points);
  std::vector<ModelScore> found;
  for (const auto& nuisance : nuisance_candidates()) {
    const auto t = Clock::now();
    ModelScore model;
    auto free = start.base_free;
    try {
      model = with_nuisance(problem, nuisance, context, base, free);
      model.identifiable = effect_parameters_identified(model, start.base_free.size());
      model.magnitude = nuisance.magnitude(model.params);
    } catch (const Error& e) {
      model.identifiable = false;
      model.note = std::string("the fit failed: ") + e.what();
      model.params = base.params;
      model.correction = base.correction;
      take_heldout(model, base);
    }
    model.effect = std::string(nuisance.id);
    model.magnitude_name = std::string(nuisance.magnitude_name);
    model.magnitude_quantity = nuisance.magnitude_quantity;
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

void fit_nuisances_on_leader(Problem& problem, const DiagnosisInput& input, const Start& start,
                             ModelScore& leader, std::vector<ModelScore>& nuisances) {
  const auto& options = *problem.options;
  const CandidateContext context = candidate_context(input.points);
  const EffectCandidate& cause = effect_candidate(leader.effect);
  // The leader's model frees what it freed: the base parameters and the effect's.
  const auto leader_free = with_parameters_of(start.base_free, cause, leader.params);
  for (auto& found : nuisances) {
    if (found.significant) continue;
    const auto t = Clock::now();
    const auto& nuisance = candidate_or_nuisance(found.effect);
    ModelScore model;
    try {
      auto free = leader_free;
      model = with_nuisance(problem, nuisance, context, leader, free);
      // As on the baseline: kept only where the two bring the held-out RMS to about the noise
      // (a 15 % "drift" once took up part of a misfit that neither explained).
      if (!effect_parameters_identified(model, leader_free.size()) ||
          !better_than(model, leader, options) ||
          !(model.heldout_rms <= options.pair_trigger_heldout_rms)) {
        continue;
      }
    } catch (const Error&) {
      continue;  // the leader's model stays as it is
    }
    found.significant = true;
    found.kept_with_cause = true;
    found.params = model.params;
    found.magnitude = nuisance.magnitude(model.params);
    found.gain = model.heldout_rms > 0 ? leader.heldout_rms / model.heldout_rms : 1.0;
    found.note = "kept on top of the cause: with " + leader.effect +
                 "'s model it lowers the held-out RMS from " + fixed(leader.heldout_rms, 2) +
                 " to " + fixed(model.heldout_rms, 2) + " sigma";
    found.seconds += seconds_since(t);
    model.effect = leader.effect;
    model.magnitude_name = leader.magnitude_name;
    model.magnitude_quantity = leader.magnitude_quantity;
    model.magnitude = cause.magnitude(model.params);
    model.gain = leader.gain;  // the cause's own
    model.significant = leader.significant;
    model.identifiable = leader.identifiable;
    model.seconds = leader.seconds + seconds_since(t);
    leader = std::move(model);
  }
}

}  // namespace hem::diagnosis_stages
