#include "hem/diagnosis/diagnosis.hpp"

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
  report.seconds = seconds_since(started);
  progress(1.0, "done");
  return report;
}

}  // namespace hem
