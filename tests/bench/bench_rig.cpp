// The virtual rig on the paper's Table 3 protocol with 1 % transducer noise: what `hem rig`
// and the demo data cost, against settling each dwell by marching alone.

#include "bench_compare.hpp"
#include "hem/presets.hpp"
#include "hem/rig.hpp"

namespace {

void rig_table3(benchmark::State& state, bool shooting) {
  const auto plan = hem::protocol("paper-table3");
  hem::RigOptions options;
  options.noise_rel = 0.01;
  options.seed = 7;
  options.time_domain.shooting = shooting;
  for (auto _ : state) {
    benchmark::DoNotOptimize(hem::run_rig(hem::preset("sample1").params, plan, options));
  }
  state.SetItemsProcessed(state.iterations());  // one item = the whole protocol
  state.counters["dwells"] = static_cast<double>(plan.size());
}

void BM_RigTable3(benchmark::State& state) {
  rig_table3(state, true);
}
BENCHMARK(BM_RigTable3)->Unit(benchmark::kMillisecond);

void BM_RigTable3_MarchingOnly(benchmark::State& state) {
  rig_table3(state, false);
}
BENCHMARK(BM_RigTable3_MarchingOnly)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  return hem::bench::run_with_comparisons(
      argc, argv,
      {{"BM_RigTable3", "BM_RigTable3_MarchingOnly",
        "rig, Table 3 with noise: shooting vs marching to settle"}});
}
