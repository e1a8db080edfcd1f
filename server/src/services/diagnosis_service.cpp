#include "services/diagnosis_service.hpp"

#include <algorithm>
#include <set>

#include "hem/diagnosis/effect_candidates.hpp"
#include "hem/fixed_points/fixed_points.hpp"
#include "hem/identification/identify.hpp"
#include "hem/identification/pim.hpp"
#include "hem/io/text.hpp"
#include "hem/support/error.hpp"
#include "hem/support/step_budget.hpp"
#include "hem_server/diagnosis_json.hpp"

namespace hem::server::services {

PreparedDiagnosis prepare_diagnosis(DiagnosisRequest request) {
  if (request.points.empty()) throw InvalidInput(request.name + ": no data points");
  PreparedDiagnosis prepared;
  prepared.input.known = std::move(request.known);
  prepared.input.points = average_repeated_points(request.points);
  // The fixed points of the report compare every pair of amplitudes: refused now, not after the
  // fit (FixedPointOptions::max_amplitudes).
  const std::size_t amplitudes = distinct_amplitudes(prepared.input.points).size();
  if (const std::size_t most = FixedPointOptions{}.max_amplitudes; amplitudes > most) {
    throw TooCostly(request.name + ": " + std::to_string(amplitudes) +
                    " distinct amplitudes, more than the " + std::to_string(most) +
                    " a diagnosis takes; give fewer amplitudes");
  }
  for (std::size_t j = 0; j < request.rubber_parts.size(); ++j) {
    const auto part = average_repeated_points(request.rubber_parts[j]);
    if (part.empty())
      throw InvalidInput(request.name + ": rubber part " + std::to_string(j + 1) +
                         " has no points");
    prepared.input.rubber_points.insert(prepared.input.rubber_points.end(), part.begin(),
                                        part.end());
    if (request.rubber_parts.size() > 1)
      prepared.input.rubber_parts.insert(prepared.input.rubber_parts.end(), part.size(), j);
  }
  const auto missing = prepared.input.known.missing_keys();
  for (const auto* key : {"Ai_m2", "di_m", "rho_kg_per_m3", "mu_pa_s"}) {
    if (std::find(missing.begin(), missing.end(), key) != missing.end()) {
      throw InvalidInput(request.name + ": the geometry lacks the key " + key +
                         " a diagnosis needs");
    }
  }
  std::set<std::string> named;
  for (const auto& candidate : request.candidates) {
    (void)effect_candidate(candidate);  // an unknown id is the caller's mistake
    // A candidate named twice would be fitted twice (hem diagnose --candidates; REST refuses
    // the repeat as it reads the body).
    if (!named.insert(candidate).second) {
      throw InvalidInput(request.name + ": candidates names " + hem::quoted(candidate) +
                         " twice; give each once");
    }
  }
  prepared.options.candidates = std::move(request.candidates);
  prepared.options.pairs = request.pairs;
  if (const auto scatter = request.part_scatter) {
    if (!(*scatter >= 0 && *scatter <= 0.5)) {
      throw InvalidInput(request.name + ": part_scatter must be between 0 and 0.5 (a fraction: " +
                         "0.03 is 3 %), got " + std::to_string(*scatter));
    }
    prepared.options.fit.rubber_part_scatter = *scatter;
    prepared.options.part_scatter_origin = "given";
  } else if (request.rubber_parts.size() > 1) {
    // Their spread (floored: kMinimumEstimatedPartScatter says why).
    const double estimated =
        estimate_rubber_part_scatter(prepared.input.rubber_points, prepared.input.rubber_parts);
    prepared.options.fit.rubber_part_scatter = std::max(estimated, kMinimumEstimatedPartScatter);
    prepared.options.part_scatter_origin =
        "estimated from " + std::to_string(request.rubber_parts.size()) + " rubber parts";
  }
  return prepared;
}

DiagnosisOutcome run_diagnosis(const PreparedDiagnosis& prepared,
                               const DiagnosisProgress& progress) {
  DiagnosisOptions options = prepared.options;
  options.progress = progress;
  DiagnosisOutcome outcome;
  outcome.report = diagnose(prepared.input, options);
  outcome.json = diagnosis_json(outcome.report);
  return outcome;
}

}  // namespace hem::server::services
