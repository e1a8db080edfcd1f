// Speed of identification on a paper-table3 data set of the virtual rig (FRF points computed
// once): fixed points + the PIM + its correction + the global fit, against the global fit alone
// started without the PIM (every parameter 20 % off, what a user has before identification).

#include <vector>

#include "bench_compare.hpp"
#include "hem/identification/global_fit.hpp"
#include "hem/identification/identify.hpp"
#include "hem/measurement/rig.hpp"
#include "hem/measurement/signal.hpp"
#include "hem/model/presets.hpp"

namespace {

struct DataSet {
  hem::IdentificationSample sample;
  std::vector<hem::FrfPoint> rubber;
};

std::vector<hem::FrfPoint> rig_points(const hem::MountParams& params, const char* protocol_name,
                                      std::uint64_t seed) {
  hem::RigOptions options;
  options.noise_rel = 0.01;
  options.seed = seed;
  return hem::estimate_frf(hem::run_rig(params, hem::protocol(protocol_name), options).dwells);
}

const DataSet& data() {
  static const DataSet set = [] {
    const hem::MountParams& truth = hem::preset("inertia-track-216").params;
    DataSet d;
    d.sample.name = "inertia-track-216";
    d.sample.points = rig_points(truth, "paper-table3", 1);
    d.sample.known.Ai_m2 = truth.Ai_m2;
    d.sample.known.li_m = truth.li_m;
    d.sample.known.di_m = truth.di_m;
    d.sample.known.rho_kg_per_m3 = truth.rho_kg_per_m3;
    d.sample.known.mu_pa_s = truth.mu_pa_s;
    d.rubber = rig_points(hem::preset("rubber").params, "case1", 2);
    return d;
  }();
  return set;
}

void identify_benchmark(
    benchmark::State& state, bool global_fit, int time_domain_passes = 0,
    hem::CorrectionMethod method = hem::CorrectionMethod::multi_harmonic_balance) {
  const auto& d = data();
  hem::IdentifyOptions options;
  options.global_fit = global_fit;
  options.time_domain_passes = time_domain_passes;
  options.correction_method = method;
  for (auto _ : state) {
    benchmark::DoNotOptimize(hem::identify(std::span(&d.sample, 1), d.rubber, options));
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["points"] = static_cast<double>(d.sample.points.size());
}

void BM_IdentifyFixedPointsPimFit(benchmark::State& state) {
  identify_benchmark(state, true);
}
BENCHMARK(BM_IdentifyFixedPointsPimFit)->Unit(benchmark::kMillisecond);

// The default of hem identify: the fit repeated twice with the describing function's error
// taken out by the periodic K* of the time-domain model, from the multi-harmonic balance (two
// Table 3 protocols of it).
void BM_IdentifyDefault(benchmark::State& state) {
  identify_benchmark(state, true, 2);
}
BENCHMARK(BM_IdentifyDefault)->Unit(benchmark::kMillisecond);

// The same with the periodic K* by the time-domain shooting: the default before the balance.
void BM_IdentifyTimeDomainShootingCorrection(benchmark::State& state) {
  identify_benchmark(state, true, 2, hem::CorrectionMethod::time_domain);
}
BENCHMARK(BM_IdentifyTimeDomainShootingCorrection)->Unit(benchmark::kMillisecond);

void BM_IdentifyFixedPointsPim(benchmark::State& state) {
  identify_benchmark(state, false);
}
BENCHMARK(BM_IdentifyFixedPointsPim)->Unit(benchmark::kMillisecond);

void fit_benchmark(benchmark::State& state, const hem::MountParams& start) {
  const auto& d = data();
  int iterations = 0;
  for (auto _ : state) {
    const auto fit = hem::fit_global(d.sample.points, start);
    iterations = fit.summary.iterations;
    benchmark::DoNotOptimize(fit);
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["lm_iterations"] = iterations;
}

void BM_GlobalFitFromPim(benchmark::State& state) {
  const auto& d = data();
  hem::IdentifyOptions options;
  options.global_fit = false;
  const auto report = hem::identify(std::span(&d.sample, 1), d.rubber, options);
  fit_benchmark(state, report.samples.front().pim_corrected.params);
}
BENCHMARK(BM_GlobalFitFromPim)->Unit(benchmark::kMillisecond);

void BM_GlobalFitFromRoughStart(benchmark::State& state) {
  hem::MountParams start = hem::preset("inertia-track-216").params;
  start.kr_n_per_m *= 1.2;
  start.br_ns_per_m *= 0.8;
  start.Ap_m2 *= 1.2;
  start.Ku_n_per_m5 *= 0.8;
  start.Df *= 1.2;
  fit_benchmark(state, start);
}
BENCHMARK(BM_GlobalFitFromRoughStart)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  return hem::bench::run_with_comparisons(
      argc, argv,
      {{"BM_IdentifyFixedPointsPimFit", "BM_GlobalFitFromRoughStart",
        "whole identification vs a global fit alone from a 20 % start"},
       {"BM_GlobalFitFromPim", "BM_GlobalFitFromRoughStart",
        "global fit started from the PIM vs from a 20 % start"},
       {"BM_IdentifyDefault", "BM_IdentifyTimeDomainShootingCorrection",
        "hem identify's default: correction by the balance vs by time-domain shooting"},
       {"BM_IdentifyDefault", "BM_IdentifyFixedPointsPimFit",
        "hem identify's default vs --no-time-domain (no correction)"}});
}
