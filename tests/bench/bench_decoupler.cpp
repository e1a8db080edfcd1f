// Speed of the time-domain model with the decoupler (docs/effects.md `decoupler`): the paper's
// Table 3 protocol on the type 2 and type 3 presets, against the same protocol on the inertia
// track alone (inertia-track-216) in the same run, and against the sharp (unsmoothed) contact
// law (on these presets it settles too; for a membrane nearer the edge of rattling it took ~9x
// longer and left dwells unsettled). One item = the whole protocol.

#include <vector>

#include "bench_compare.hpp"
#include "hem/measurement/rig.hpp"
#include "hem/model/presets.hpp"
#include "hem/model/time_domain.hpp"

namespace {

void run_table3(benchmark::State& state, const char* preset,
                const hem::TimeDomainOptions& options = {}) {
  const auto& params = hem::preset(preset).params;
  const auto points = hem::protocol("paper-table3");
  int not_converged = 0;
  for (auto _ : state) {
    not_converged = 0;
    for (const auto& p : points) {
      const auto r = hem::simulate_dwell(params, p.frequency_hz, p.amplitude_m, options);
      if (!r.summary.converged) ++not_converged;
      benchmark::DoNotOptimize(r.stiffness_n_per_m);
    }
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["dwells"] = static_cast<double>(points.size());
  state.counters["not_converged"] = not_converged;
}

void BM_Table3_InertiaTrack(benchmark::State& state) {
  run_table3(state, "inertia-track-216");
}
BENCHMARK(BM_Table3_InertiaTrack)->Unit(benchmark::kMillisecond);

void BM_Table3_TrackDecoupler(benchmark::State& state) {
  run_table3(state, "track-decoupler");
}
BENCHMARK(BM_Table3_TrackDecoupler)->Unit(benchmark::kMillisecond);

void BM_Table3_TrackDecouplerPlate(benchmark::State& state) {
  run_table3(state, "track-decoupler-plate");
}
BENCHMARK(BM_Table3_TrackDecouplerPlate)->Unit(benchmark::kMillisecond);

void BM_Table3_TrackDecoupler_SharpContact(benchmark::State& state) {
  hem::TimeDomainOptions sharp;
  sharp.decoupler_contact_smoothing = 0;
  run_table3(state, "track-decoupler", sharp);
}
BENCHMARK(BM_Table3_TrackDecoupler_SharpContact)->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  return hem::bench::run_with_comparisons(
      argc, argv,
      {{"BM_Table3_TrackDecoupler", "BM_Table3_InertiaTrack",
        "Table 3 protocol: type 2 (decoupler) vs type 1 (track only)"},
       {"BM_Table3_TrackDecouplerPlate", "BM_Table3_InertiaTrack",
        "Table 3 protocol: type 3 (decoupler, plate) vs type 1 (track only)"},
       {"BM_Table3_TrackDecoupler", "BM_Table3_TrackDecoupler_SharpContact",
        "Table 3 protocol, type 2: contact smoothed over 10 % of the gap vs sharp"}});
}
