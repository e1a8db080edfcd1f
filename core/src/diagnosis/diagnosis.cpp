#include "hem/diagnosis/diagnosis.hpp"

#include <string>

#include "diagnosis_stages.hpp"
#include "hem/diagnosis/effect_candidates.hpp"

namespace hem {

namespace diagnosis_stages {

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

}  // namespace diagnosis_stages

// The flow: the paper's method, the baseline, every candidate, the pairs, the decision, the
// report. The stages are in diagnosis_stages.hpp, each in a file of its own.
DiagnosisReport diagnose(const DiagnosisInput& given, const DiagnosisOptions& options) {
  using namespace diagnosis_stages;
  const auto started = Clock::now();
  // The points get their positions in the test from their order (the drift through the test, a
  // nuisance).
  DiagnosisInput input = given;
  input.points = with_test_positions(std::move(input.points));
  const Progress progress = [&](double fraction, const std::string& stage) {
    if (options.progress) options.progress(fraction, stage);
  };
  const auto ids = checked_candidate_ids(input, options);

  // Start: the paper's method (corrected PIM).
  progress(0.0, "identifying the paper's parameters (PIM)");
  Start start = start_from_paper_method(input);
  Problem problem{input.points, input.rubber_points, input.rubber_parts,
                  make_folds(input.points, frequency_bands(input.points, 6)), &options};
  DiagnosisReport report;
  for (const auto& fold : problem.folds)
    report.fold_names.push_back(fold.name);
  if (!start.note.empty()) report.notes.push_back(start.note);

  // 1. The baseline, with the describing function's error taken out (twice, to converge).
  progress(0.02, "fitting the paper's model");
  fit_baseline(problem, input, start, report.baseline);
  // 1a. Lone bad dwells, named and kept out of every model's evidence; looked for again once
  // without them (a second may hide under the first's pull on the fit).
  std::vector<FrfPoint> excluded_points;
  for (int round = 0; round < 2; ++round) {
    const auto lone = lone_dwells(
        input.points, predict(report.baseline.params, input.points, report.baseline.correction),
        options.fit.fallback_relative_uncertainty);
    if (lone.empty()) break;
    for (const auto& d : lone)
      excluded_points.push_back(input.points[d.index]);
    progress(0.03, "refitting the paper's model without " + std::to_string(lone.size()) +
                       " lone bad dwell" + (lone.size() > 1 ? "s" : ""));
    report.excluded_dwells.insert(report.excluded_dwells.end(), lone.begin(), lone.end());
    input.points = without_dwells(input.points, lone);
    problem.points = input.points;
    problem.folds = make_folds(input.points, frequency_bands(input.points, 6));
    report.fold_names.clear();
    for (const auto& fold : problem.folds)
      report.fold_names.push_back(fold.name);
    report.baseline = {};
    fit_baseline(problem, input, start, report.baseline);
  }
  if (!excluded_points.empty()) {
    // Their numbers against the model fitted without them, not the one they pulled.
    const auto& params = report.baseline.params;
    const auto correction = options.describing_function_correction
                                ? describing_function_correction(params, excluded_points)
                                : std::vector<std::complex<double>>{};
    measure_against_final(report.excluded_dwells, excluded_points, input.points,
                          predict(params, input.points, report.baseline.correction),
                          predict(params, excluded_points, correction),
                          options.fit.fallback_relative_uncertainty);
  }
  note_unused_folds(problem, report.notes);
  report.describing_function = describing_function_cost(report.baseline, input.points);

  // 1b. The nuisances real data carry, kept in the baseline where the data support them.
  progress(0.05, "fitting the nuisances (rubber softening with amplitude, drift through the test)");
  report.nuisances = fit_nuisances(problem, input, start, report.baseline);

  // 2. Every candidate, fitted with the base parameters, then scored on the folds.
  const double total_steps = static_cast<double>(ids.size()) + (options.pairs ? 3.0 : 0.0) + 1.0;
  report.ranking =
      fit_candidates(problem, input, start, report.baseline, ids, total_steps, progress);

  // 2b. The nuisances the baseline could not take, on top of a significant leader.
  if (!report.ranking.empty() && report.ranking.front().significant) {
    fit_nuisances_on_leader(problem, input, start, report.ranking.front(), report.nuisances);
  }

  // 3. Pairs of effects, where the leading effect leaves more than the noise.
  if (const ModelScore* leader = pair_leader(report.ranking, options)) {
    progress((1.0 + static_cast<double>(ids.size())) / total_steps, "fitting pairs of effects");
    report.pairs = fit_pairs(problem, input, start, report.baseline, *leader, report.ranking);
  }

  // 4. The decision and the report.
  progress(0.97, "writing the report");
  decide(report, options);
  // The limits of these data against the model named (the baseline when none is): what else
  // would have been seen.
  std::vector<FreeParameter> named_free = start.base_free;
  for (const auto& id : report.causes)
    named_free =
        with_parameters_of(std::move(named_free), effect_candidate(id), report.extended.params);
  report.detection_limits = detection_limits(input, report.extended, named_free, options);
  report.plan_advice = plan_advice(input, report);
  write_report(report, input, options);
  // What is wrong with the data comes before anything about the mount.
  if (!report.excluded_dwells.empty()) {
    std::string dwells;
    for (const auto& d : report.excluded_dwells)
      dwells += (dwells.empty() ? "" : "; ") + d.text;
    const auto n = report.excluded_dwells.size();
    report.notes.insert(report.notes.begin(),
                        "Lone bad dwell" + std::string(n > 1 ? "s" : "") + ": " + dwells + ".");
    report.summary = std::to_string(n) + " lone bad dwell" + (n > 1 ? "s" : "") +
                     " left out before the diagnosis (" + dwells + "). " + report.summary;
  }
  report.seconds = seconds_since(started);
  progress(1.0, "done");
  return report;
}

}  // namespace hem
