// Speed of the time-domain model with the decoupler (effects.md `decoupler`): the paper's
// Table 3 protocol on the type 2 and type 3 presets, against the same protocol on the inertia
// track alone (inertia-track-216) in the same run, and against the sharp (unsmoothed) contact
// law (on these presets it settles too; for a membrane nearer the edge of rattling it took ~9x
// longer and left dwells unsettled). One item = the whole protocol.

#include <vector>

#include "bench_compare.hpp"
#include "hem/presets.hpp"
#include "hem/time_domain.hpp"
#include "hem/units.hpp"

namespace {

using hem::units::mm_to_m;

struct Point {
  double f_hz, a_m;
};

// Table 3 of the paper: Case 1 (2-50 Hz step 2, 0.4-1.0 mm), Case 2 (20-200 Hz step 5,
// 0.05 and 0.1 mm).
std::vector<Point> table3_protocol() {
  std::vector<Point> points;
  for (double a : {0.4, 0.6, 0.8, 1.0}) {
    for (int f = 2; f <= 50; f += 2)
      points.push_back({double(f), mm_to_m(a)});
  }
  for (double a : {0.05, 0.1}) {
    for (int f = 20; f <= 200; f += 5)
      points.push_back({double(f), mm_to_m(a)});
  }
  return points;
}

void protocol(benchmark::State& state, const char* preset,
              const hem::TimeDomainOptions& options = {}) {
  const auto& params = hem::preset(preset).params;
  const auto points = table3_protocol();
  int not_converged = 0;
  for (auto _ : state) {
    not_converged = 0;
    for (const auto& p : points) {
      const auto r = hem::simulate_dwell(params, p.f_hz, p.a_m, options);
      if (!r.summary.converged) ++not_converged;
      benchmark::DoNotOptimize(r.stiffness_n_per_m);
    }
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["dwells"] = static_cast<double>(points.size());
  state.counters["not_converged"] = not_converged;
}

void BM_Table3_InertiaTrack(benchmark::State& state) {
  protocol(state, "inertia-track-216");
}
BENCHMARK(BM_Table3_InertiaTrack)->Unit(benchmark::kMillisecond);

void BM_Table3_TrackDecoupler(benchmark::State& state) {
  protocol(state, "track-decoupler");
}
BENCHMARK(BM_Table3_TrackDecoupler)->Unit(benchmark::kMillisecond);

void BM_Table3_TrackDecouplerPlate(benchmark::State& state) {
  protocol(state, "track-decoupler-plate");
}
BENCHMARK(BM_Table3_TrackDecouplerPlate)->Unit(benchmark::kMillisecond);

void BM_Table3_TrackDecoupler_SharpContact(benchmark::State& state) {
  hem::TimeDomainOptions sharp;
  sharp.decoupler_contact_smoothing = 0;
  protocol(state, "track-decoupler", sharp);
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
