// The virtual rig on the paper's Table 3 protocol with 1 % transducer noise: what `hem rig`
// and the demo data cost, against settling each dwell by marching alone, and against the same
// run on one thread. Wall time: the dwells run on every core of the thread pool.

#include "bench_compare.hpp"
#include "hem/measurement/rig.hpp"
#include "hem/model/presets.hpp"
#include "hem/support/thread_pool.hpp"

namespace {

void rig_table3(benchmark::State& state, bool shooting,
                unsigned threads = hem::default_thread_count()) {
  hem::set_thread_count(threads);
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
  state.counters["threads"] = threads;
  hem::set_thread_count(hem::default_thread_count());
}

void BM_RigTable3(benchmark::State& state) {
  rig_table3(state, true);
}
BENCHMARK(BM_RigTable3)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_RigTable3_OneThread(benchmark::State& state) {
  rig_table3(state, true, 1);
}
BENCHMARK(BM_RigTable3_OneThread)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_RigTable3_MarchingOnly(benchmark::State& state) {
  rig_table3(state, false);
}
BENCHMARK(BM_RigTable3_MarchingOnly)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
  return hem::bench::run_with_comparisons(
      argc, argv,
      {{"BM_RigTable3", "BM_RigTable3_MarchingOnly",
        "rig, Table 3 with noise: shooting vs marching to settle"},
       {"BM_RigTable3", "BM_RigTable3_OneThread", "rig, Table 3: every core vs one thread"}});
}
