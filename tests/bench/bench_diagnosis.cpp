// Speed of a full diagnosis (every candidate effect, every held-out fold, pairs where the best
// single effect leaves a residue) of one paper-table3 data set of the virtual rig, wall time on
// the thread pool (every core; targets: <= 3 s for null data and a hidden mass, <= 10 s for
// every demo sample, of which the decoupler with plate is the dearest). Printed per candidate
// (counters s_<effect>, wall time of each, overlapping), beside the same null diagnosis on one
// thread and the paper's identification alone (PIM + global fit) on the same data, in the same
// run.

#include <time.h>

#include <vector>

#include "bench_compare.hpp"
#include "hem/diagnosis/diagnosis.hpp"
#include "hem/identification/identify.hpp"
#include "hem/measurement/rig.hpp"
#include "hem/measurement/signal.hpp"
#include "hem/model/presets.hpp"
#include "hem/support/thread_pool.hpp"

namespace {

// Table 3 from the rig, with the geometry and fluid known as the diagnosis takes them.
hem::DiagnosisInput rig_data(const hem::MountParams& truth, const hem::RigOptions& options) {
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

hem::DiagnosisInput data_with(const char* effect) {
  hem::MountParams truth = hem::preset("inertia-track-216").params;
  if (std::string(effect) == "drive_point_mass") truth.effects.drive_point_mass = {0.04};
  hem::RigOptions options;
  options.noise_rel = 0.01;
  options.seed = 1;
  return rig_data(truth, options);
}

// The demo data of `hem serve` for samples 5-6 (api_rig.cpp, seed_demo_data): the decoupler
// with the disturbing plate, Table 3, 1 % noise, 2 % scatter, seed 5.
hem::DiagnosisInput demo_decoupler_plate() {
  hem::RigOptions options;
  options.noise_rel = 0.01;
  options.scatter_rel = 0.02;
  options.seed = 5;
  return rig_data(hem::preset("track-decoupler-plate").params, options);
}

double process_cpu_seconds() {
  timespec t{};
  ::clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

void diagnosis_benchmark(benchmark::State& state, const hem::DiagnosisInput& input,
                         unsigned threads = hem::default_thread_count()) {
  hem::set_thread_count(threads);
  hem::DiagnosisReport report;
  const double cpu_before = process_cpu_seconds();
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
  state.counters["threads"] = threads;
  // Every thread's CPU time: the wall time a quiet machine with that many free cores would
  // approach, when the machine is shared with other work.
  state.counters["cpu_s_all_threads"] =
      (process_cpu_seconds() - cpu_before) / static_cast<double>(state.iterations());
  hem::set_thread_count(hem::default_thread_count());
}

// Wall time, not the main thread's CPU time: the work is on every core.
void BM_DiagnoseNullData(benchmark::State& state) {
  diagnosis_benchmark(state, data_with("none"));
}
BENCHMARK(BM_DiagnoseNullData)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

void BM_DiagnoseNullDataOneThread(benchmark::State& state) {
  diagnosis_benchmark(state, data_with("none"), 1);
}
BENCHMARK(BM_DiagnoseNullDataOneThread)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

void BM_DiagnoseHiddenMass(benchmark::State& state) {
  diagnosis_benchmark(state, data_with("drive_point_mass"));
}
BENCHMARK(BM_DiagnoseHiddenMass)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

void BM_DiagnoseDecouplerPlateDemo(benchmark::State& state) {
  diagnosis_benchmark(state, demo_decoupler_plate());
}
BENCHMARK(BM_DiagnoseDecouplerPlateDemo)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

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
       {"BM_DiagnoseNullData", "BM_DiagnoseNullDataOneThread",
        "the same diagnosis on every core vs on one thread"},
       {"BM_DiagnoseHiddenMass", "BM_IdentifyPimAndGlobalFit",
        "the same with a hidden drive-point mass (one winner re-corrected)"},
       {"BM_DiagnoseDecouplerPlateDemo", "BM_DiagnoseNullData",
        "the decoupler-plate demo sample (5) vs null data"}});
}
