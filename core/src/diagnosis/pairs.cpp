// Pairs of effects: the leading effect with each other one, and any two of the next leaders.
#include <algorithm>
#include <optional>

#include "diagnosis_stages.hpp"
#include "hem/diagnosis/effect_candidates.hpp"
#include "hem/identification/pim.hpp"
#include "hem/model/model_term.hpp"
#include "hem/support/error.hpp"
#include "hem/support/thread_pool.hpp"

namespace hem::diagnosis_stages {
namespace {

// Every effect present in `from` set in `into` as well (with from's values).
void add_effects(Effects& into, const Effects& from) {
  for (const auto* term : model_terms())
    term->copy(from, into);
}

// A pair fitted on all data, before it is scored on the folds.
struct Trial {
  ModelScore score;
  std::vector<FreeParameter> free;
  ModelFitResult fit;
  const ModelScore* first = nullptr;
  double seconds = 0;
};

// The pairs to try: the leader with each other effect, and any two of the next `pair_leaders`
// - 1 that fit all data better than the paper's model.
std::vector<std::pair<const ModelScore*, const ModelScore*>> pair_combinations(
    const ModelScore& leader, const std::vector<ModelScore>& ranking,
    const DiagnosisOptions& options) {
  std::vector<std::pair<const ModelScore*, const ModelScore*>> combinations;
  // Not only effects identified alone: under a dominant first effect a second one may sit at
  // its bound when fitted alone (a lag at 0 under a mass); the pair's own fit decides.
  for (std::size_t j = 1; j < ranking.size(); ++j)
    combinations.emplace_back(&leader, &ranking[j]);
  // The next leaders, the channel's artefacts counted once: a delay and a low-pass between the
  // channels imitate each other to first order in w tau, so a second of them behind the first
  // is the same leader again, not another one (it pushed entrained air out of the three under
  // rubber viscoelasticity in the orifice).
  const auto is_rig_artefact = [](const ModelScore& m) {
    return effect_info(m.effect).kind == EffectKind::rig_artefact;
  };
  bool artefact_counted = is_rig_artefact(leader);
  std::vector<const ModelScore*> next;
  const auto wanted = static_cast<std::size_t>(std::max(options.pair_leaders - 1, 0));
  for (std::size_t i = 1; i < ranking.size() && next.size() < wanted; ++i) {
    if (is_rig_artefact(ranking[i])) {
      if (artefact_counted) continue;
      artefact_counted = true;
    }
    next.push_back(&ranking[i]);
  }
  for (std::size_t i = 0; i < next.size(); ++i) {
    for (std::size_t j = i + 1; j < next.size(); ++j) {
      // Each fits all data better than the paper's model (BIC), not necessarily by enough
      // alone (entrained air under rubber in the orifice: gain 1.03).
      if (next[i]->scored && next[j]->scored) combinations.emplace_back(next[i], next[j]);
    }
  }
  return combinations;
}

// Every pair fitted on all data, each on a core, into its own slot; those whose BIC is below
// the leader's by the margin kept in order, then the best `pair_candidates` by BIC.
std::vector<Trial> fit_trials(
    const std::vector<std::pair<const ModelScore*, const ModelScore*>>& combinations,
    const DiagnosisInput& input, const DiagnosisOptions& options, const Start& start,
    const ModelScore& leader) {
  std::vector<std::optional<Trial>> fitted(combinations.size());
  parallel_for(combinations.size(), [&](std::size_t k) {
    const auto [first, second] = combinations[k];
    const auto t = Clock::now();
    const auto& a = effect_candidate(first->effect);
    const auto& b = effect_candidate(second->effect);
    MountParams p = first->params;
    // The second effect as fitted alone (a candidate's fit carries only its own effect).
    add_effects(p.effects, second->params.effects);
    Trial trial;
    trial.first = first;
    trial.free = with_parameters_of(with_parameters_of(start.base_free, a, p), b, p);
    trial.score.effect = std::string(a.id) + "+" + std::string(b.id);
    try {
      ModelFitOptions pair_options = options.fit;
      pair_options.max_iterations = std::min(pair_options.max_iterations, 25);
      trial.fit =
          fit_model({input.points, first->correction, input.rubber_points, input.rubber_parts}, p,
                    trial.free, pair_options);
    } catch (const Error&) {
      return;
    }
    if (!trial.fit.summary.usable) return;
    trial.score.bic = bic_of(trial.fit, trial.free.size());
    trial.seconds = seconds_since(t);
    if (leader.bic - trial.score.bic > options.bic_margin) fitted[k] = std::move(trial);
  });
  std::vector<Trial> trials;
  for (auto& trial : fitted) {
    if (trial) trials.push_back(std::move(*trial));
  }
  std::sort(trials.begin(), trials.end(),
            [](const Trial& x, const Trial& y) { return x.score.bic < y.score.bic; });
  if (static_cast<int>(trials.size()) > options.pair_candidates) {
    trials.resize(static_cast<std::size_t>(options.pair_candidates));
  }
  return trials;
}

}  // namespace

// Pairs are tried where the leading effect leaves more than the noise (a second effect has
// nothing to explain when one brings the held-out RMS to the noise).
const ModelScore* pair_leader(const std::vector<ModelScore>& ranking,
                              const DiagnosisOptions& options) {
  const ModelScore* leader =
      !ranking.empty() && ranking.front().significant ? &ranking.front() : nullptr;
  if (options.pairs && leader && leader->heldout_rms > options.pair_trigger_heldout_rms) {
    return leader;
  }
  return nullptr;
}

// The second effect need not win alone: under a dominant first effect it may not (a
// force-sensor lag under a drive-point mass). Nor need the leader be one of the two: a third
// effect can imitate the sum of two better than either does alone (a lag in place of rubber and
// entrained air in the orifice). Every pair is fitted on all data (cheap); the best
// `pair_candidates` by BIC are scored on the folds with their own correction.
std::vector<ModelScore> fit_pairs(Problem& problem, const DiagnosisInput& input, const Start& start,
                                  const ModelScore& base, const ModelScore& leader,
                                  const std::vector<ModelScore>& ranking) {
  const auto& options = *problem.options;
  auto trials =
      fit_trials(pair_combinations(leader, ranking, options), input, options, start, leader);
  // The kept pairs scored on the folds, each on a core, into its own slot.
  std::vector<std::optional<ModelScore>> scored(trials.size());
  parallel_for(trials.size(), [&](std::size_t k) {
    auto& trial = trials[k];
    const auto t = Clock::now();
    ModelScore pair = std::move(trial.score);
    try {
      pair.correction = options.describing_function_correction
                            ? describing_function_correction(trial.fit.params, input.points)
                            : std::vector<std::complex<double>>{};
      score(problem, pair, trial.fit.params, trial.free);
      pair.identifiable = effect_parameters_identified(pair, start.base_free.size());
    } catch (const Error&) {
      return;
    }
    const auto& first = effect_candidate(trial.first->effect);
    pair.magnitude = first.magnitude(pair.params);  // the first effect's size
    pair.magnitude_name = std::string(first.magnitude_name);
    pair.magnitude_quantity = first.magnitude_quantity;
    pair.gain = pair.heldout_rms > 0 ? base.heldout_rms / pair.heldout_rms : 1.0;
    pair.significant = pair.identifiable && better_than(pair, leader, options);
    pair.seconds = trial.seconds + seconds_since(t);
    scored[k] = std::move(pair);
  });
  std::vector<ModelScore> pairs;
  for (auto& pair : scored) {
    if (pair) pairs.push_back(std::move(*pair));
  }
  std::sort(pairs.begin(), pairs.end(),
            [](const ModelScore& x, const ModelScore& y) { return x.heldout_rms < y.heldout_rms; });
  return pairs;
}

}  // namespace hem::diagnosis_stages
