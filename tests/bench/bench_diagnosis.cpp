// Speed of a full diagnosis (every candidate effect, every held-out fold, pairs where the best
// single effect leaves a residue) of one paper-table3 data set of the virtual rig: target
// <= 10 s on one core. Printed per candidate (counters s_<effect>) and against the paper's
// identification alone (PIM + global fit) on the same data, in the same run.

#include <vector>

#include "bench_compare.hpp"
#include "hem/diagnosis.hpp"
#include "hem/identify.hpp"
#include "hem/presets.hpp"
#include "hem/rig.hpp"
#include "hem/signal.hpp"

namespace {

hem::DiagnosisInput data_with(const char* effect) {
  hem::MountParams truth = hem::preset("inertia-track-216").params;
  if (std::string(effect) == "drive_point_mass") truth.effects.drive_point_mass = {0.04};
  hem::RigOptions options;
  options.noise_rel = 0.01;
  options.seed = 1;
  hem::DiagnosisInput input;
  input.points =
      hem::estimate_frf(hem::run_rig(truth, hem::protocol("paper-table3"), options).dwells);
  input.known.Ai_m2 = truth.Ai_m2;
  input.known.li_m = truth.li_m;
  input.known.di_m = truth.di_m;
  input.known.rho_kg_per_m3 = truth.rho_kg_per_m3;
  input.known.mu_pa_s = truth.mu_pa_s;
  return input;
}

void diagnosis_benchmark(benchmark::State& state, const char* effect) {
  const hem::DiagnosisInput input = data_with(effect);
  hem::DiagnosisReport report;
  for (auto _ : state) {
    report = hem::diagnose(input);
    benchmark::DoNotOptimize(report);
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel("cause " + report.cause);
  state.counters["s_baseline"] = report.baseline.seconds;
  for (const auto& m : report.ranking)
    state.counters["s_" + m.effect] = m.seconds;
  double pairs = 0;
  for (const auto& m : report.pairs)
    pairs += m.seconds;
  state.counters["s_pairs"] = pairs;
  state.counters["folds"] = static_cast<double>(report.fold_names.size());
}

void BM_DiagnoseNullData(benchmark::State& state) {
  diagnosis_benchmark(state, "none");
}
BENCHMARK(BM_DiagnoseNullData)->Unit(benchmark::kSecond)->Iterations(1);

void BM_DiagnoseHiddenMass(benchmark::State& state) {
  diagnosis_benchmark(state, "drive_point_mass");
}
BENCHMARK(BM_DiagnoseHiddenMass)->Unit(benchmark::kSecond)->Iterations(1);

void BM_IdentifyPimAndGlobalFit(benchmark::State& state) {
  const hem::DiagnosisInput input = data_with("none");
  const hem::IdentificationSample sample{"sample", input.points, input.known};
  for (auto _ : state)
    benchmark::DoNotOptimize(hem::identify(std::span(&sample, 1), {}));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_IdentifyPimAndGlobalFit)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  return hem::bench::run_with_comparisons(
      argc, argv,
      {{"BM_DiagnoseNullData", "BM_IdentifyPimAndGlobalFit",
        "a full diagnosis (8 candidates x 12 folds, time-domain corrections) vs identification"},
       {"BM_DiagnoseHiddenMass", "BM_IdentifyPimAndGlobalFit",
        "the same with a hidden drive-point mass (one winner re-corrected)"}});
}
