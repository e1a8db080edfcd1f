// Speed of the paper's model: the equivalent-linear evaluation against the paper's own search,
// and the time-domain Table 3 protocol with shooting against settling by marching alone.

#include <vector>

#include "bench_compare.hpp"
#include "hem/measurement/rig.hpp"
#include "hem/model/equivalent_linear.hpp"
#include "hem/model/paper_search.hpp"
#include "hem/model/presets.hpp"
#include "hem/model/time_domain.hpp"
#include "hem/support/units.hpp"

namespace {

using hem::units::mm_to_m;

struct Point {
  double f_hz, a_m;
};

void BM_EquivalentLinear(benchmark::State& state) {
  const hem::EquivalentLinearModel model(hem::preset("sample1").params);
  std::vector<Point> grid;
  for (double a = 0.05; a <= 1.0; a += 0.05) {
    for (double f = 1; f <= 200; f += 1)
      grid.push_back({f, mm_to_m(a)});
  }
  for (auto _ : state) {
    for (const auto& p : grid)
      benchmark::DoNotOptimize(model.stiffness(p.f_hz, p.a_m));
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(grid.size()));
}
BENCHMARK(BM_EquivalentLinear);

// The paper's search at the precision of the comparison: step = 1e-9 of the root, so about
// 1e9 evaluations of |Hf| for one point. One point at 16 Hz, 0.4 mm.
void BM_PaperSearch_1e9(benchmark::State& state) {
  const hem::EquivalentLinearModel model(hem::preset("sample1").params);
  const double a = mm_to_m(0.4);
  const double exact = model.solve_fluid_amplitude(16, a).fluid_amplitude_m;
  for (auto _ : state) {
    const auto r = hem::paper_search_fluid_amplitude(model, 16, a, 1e-9 * exact);
    benchmark::DoNotOptimize(model.stiffness_at_fluid_amplitude(16, r.fluid_amplitude_m));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_PaperSearch_1e9)->Iterations(1)->Unit(benchmark::kSecond);

void time_domain_protocol(benchmark::State& state, bool shooting) {
  const auto& params = hem::preset("sample1").params;
  const auto protocol = hem::protocol("paper-table3");
  hem::TimeDomainOptions options;
  options.shooting = shooting;
  for (auto _ : state) {
    for (const auto& p : protocol) {
      benchmark::DoNotOptimize(hem::simulate_dwell(params, p.frequency_hz, p.amplitude_m, options));
    }
  }
  state.SetItemsProcessed(state.iterations());  // one item = the whole protocol
  state.counters["dwells"] = static_cast<double>(protocol.size());
}

void BM_TimeDomainTable3(benchmark::State& state) {
  time_domain_protocol(state, true);
}
BENCHMARK(BM_TimeDomainTable3)->Unit(benchmark::kMillisecond);

void BM_TimeDomainTable3_MarchingOnly(benchmark::State& state) {
  time_domain_protocol(state, false);
}
BENCHMARK(BM_TimeDomainTable3_MarchingOnly)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  return hem::bench::run_with_comparisons(
      argc, argv,
      {{"BM_EquivalentLinear", "BM_PaperSearch_1e9",
        "equivalent-linear points: exact solve vs the paper's search (1e-9)"},
       {"BM_TimeDomainTable3", "BM_TimeDomainTable3_MarchingOnly",
        "time-domain Table 3 protocol: shooting vs marching to settle"}});
}
