// The periodic steady state by the multi-harmonic balance against the time-domain shooting it
// is checked against (tests/core/model/test_multi_harmonic_balance.cpp, K* within 1e-4): one dwell
// of sample 1 near its resonance, one of the decoupler preset with the membrane on its cage, and
// the paper's Table 3 protocol (174 dwells) on sample 1.

#include "bench_compare.hpp"
#include "hem/measurement/rig.hpp"
#include "hem/model/multi_harmonic_balance.hpp"
#include "hem/model/presets.hpp"
#include "hem/model/time_domain.hpp"

namespace {

constexpr double kMm = 1e-3;

void multi_harmonic_dwell(benchmark::State& state, const char* preset, double f_hz, double a_m) {
  const hem::MultiHarmonicBalanceModel model(hem::preset(preset).params);
  int harmonics = 0;
  for (auto _ : state) {
    const auto s = model.solve(f_hz, a_m);
    harmonics = s.harmonics;
    benchmark::DoNotOptimize(s);
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["harmonics"] = harmonics;
}

void time_domain_dwell(benchmark::State& state, const char* preset, double f_hz, double a_m) {
  const auto& params = hem::preset(preset).params;
  hem::TimeDomainOptions options;
  options.harmonics = 1;
  for (auto _ : state)
    benchmark::DoNotOptimize(hem::simulate_dwell(params, f_hz, a_m, options));
  state.SetItemsProcessed(state.iterations());
}

void BM_MultiHarmonicDwellSample1(benchmark::State& state) {
  multi_harmonic_dwell(state, "inertia-track-216", 16, 1.0 * kMm);
}
BENCHMARK(BM_MultiHarmonicDwellSample1)->Unit(benchmark::kMicrosecond);

void BM_TimeDomainDwellSample1(benchmark::State& state) {
  time_domain_dwell(state, "inertia-track-216", 16, 1.0 * kMm);
}
BENCHMARK(BM_TimeDomainDwellSample1)->Unit(benchmark::kMicrosecond);

void BM_MultiHarmonicDwellDecoupler(benchmark::State& state) {
  multi_harmonic_dwell(state, "track-decoupler", 14, 0.8 * kMm);
}
BENCHMARK(BM_MultiHarmonicDwellDecoupler)->Unit(benchmark::kMillisecond);

void BM_TimeDomainDwellDecoupler(benchmark::State& state) {
  time_domain_dwell(state, "track-decoupler", 14, 0.8 * kMm);
}
BENCHMARK(BM_TimeDomainDwellDecoupler)->Unit(benchmark::kMillisecond);

void BM_MultiHarmonicTable3(benchmark::State& state) {
  const hem::MultiHarmonicBalanceModel model(hem::preset("sample1").params);
  const auto protocol = hem::protocol("paper-table3");
  for (auto _ : state) {
    for (const auto& p : protocol)
      benchmark::DoNotOptimize(model.solve(p.frequency_hz, p.amplitude_m));
  }
  state.SetItemsProcessed(state.iterations());  // one item = the whole protocol
  state.counters["dwells"] = static_cast<double>(protocol.size());
}
BENCHMARK(BM_MultiHarmonicTable3)->Unit(benchmark::kMillisecond);

void BM_TimeDomainTable3(benchmark::State& state) {
  const auto& params = hem::preset("sample1").params;
  const auto protocol = hem::protocol("paper-table3");
  for (auto _ : state) {
    for (const auto& p : protocol)
      benchmark::DoNotOptimize(hem::simulate_dwell(params, p.frequency_hz, p.amplitude_m));
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["dwells"] = static_cast<double>(protocol.size());
}
BENCHMARK(BM_TimeDomainTable3)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  return hem::bench::run_with_comparisons(
      argc, argv,
      {{"BM_MultiHarmonicDwellSample1", "BM_TimeDomainDwellSample1",
        "periodic K*, sample 1 at 16 Hz, 1 mm: balance vs shooting"},
       {"BM_MultiHarmonicDwellDecoupler", "BM_TimeDomainDwellDecoupler",
        "periodic K*, decoupler at 14 Hz, 0.8 mm: balance vs shooting"},
       {"BM_MultiHarmonicTable3", "BM_TimeDomainTable3",
        "Table 3 protocol on sample 1: balance vs shooting"}});
}
