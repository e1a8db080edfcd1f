// FRF extraction per dwell (32 periods x 32 points, 10 harmonics): the single-bin DFT path against
// the least-squares path on the same data.

#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <random>

#include "hem/measurement/signal.hpp"

namespace {

hem::DwellSignals noisy_dwell() {
  const double f_hz = 12.5, a_m = 1e-3, k = 2.0e5, k2 = 8.0e4;
  const double w = 2.0 * std::numbers::pi * f_hz;
  std::mt19937_64 rng(1);
  std::normal_distribution<double> noise(0.0, 0.01 / std::sqrt(2.0));
  hem::DwellSignals d;
  d.amplitude_m = a_m;
  d.frequency_hz = f_hz;
  for (int i = 0; i < 32 * 32; ++i) {
    const double t = i / (32.0 * f_hz);
    d.time_s.push_back(t);
    d.displacement_m.push_back(a_m * (std::cos(w * t) + noise(rng)));
    d.force_n.push_back(a_m * (k * std::cos(w * t) - k2 * std::sin(w * t)) +
                        a_m * std::hypot(k, k2) * noise(rng));
  }
  return d;
}

void BM_DwellDft(benchmark::State& state) {
  const hem::DwellSignals dwell = noisy_dwell();
  for (auto _ : state)
    benchmark::DoNotOptimize(hem::estimate_dwell(dwell));
}
BENCHMARK(BM_DwellDft)->Unit(benchmark::kMicrosecond);

void BM_DwellLeastSquares(benchmark::State& state) {
  const hem::DwellSignals dwell = noisy_dwell();
  hem::DwellEstimationOptions options;
  options.force_least_squares = true;
  for (auto _ : state)
    benchmark::DoNotOptimize(hem::estimate_dwell(dwell, options));
}
BENCHMARK(BM_DwellLeastSquares)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
