// Speed of the fixed-point search on a paper-table3 data set of the virtual rig (174 dwells,
// 1 % noise; K* precomputed outside the timed loop), against the naive finder in the same run:
// every pair, every property, linear interpolation at every change of sign of the difference,
// no significance test, no local fit, no clustering (what a spreadsheet does, and what the
// search adds to it: noise rejection, the rational fit, uncertainties and clusters).

#include <algorithm>
#include <cmath>
#include <complex>
#include <map>
#include <vector>

#include "bench_compare.hpp"
#include "hem/fixed_points/fixed_points.hpp"
#include "hem/measurement/rig.hpp"
#include "hem/measurement/signal.hpp"
#include "hem/model/equivalent_linear.hpp"
#include "hem/model/presets.hpp"

namespace {

const std::vector<hem::FrfPoint>& table3_points() {
  static const std::vector<hem::FrfPoint> points = [] {
    hem::RigOptions options;
    options.noise_rel = 0.01;
    options.seed = 1;
    const auto run =
        hem::run_rig(hem::preset("sample1").params, hem::protocol("paper-table3"), options);
    return hem::estimate_frf(run.dwells);
  }();
  return points;
}

// The baseline: linear interpolation at each change of sign, all pairs, all properties.
std::vector<hem::Crossing> naive_crossings(std::span<const hem::FrfPoint> points) {
  std::map<double, std::map<double, std::complex<double>>> curves;  // amplitude -> f -> K*
  for (const auto& p : points)
    curves[p.amplitude_m][p.frequency_hz] = p.stiffness_n_per_m;
  std::vector<hem::Crossing> crossings;
  for (auto a = curves.begin(); a != curves.end(); ++a) {
    for (auto b = std::next(a); b != curves.end(); ++b) {
      for (const hem::Property property : hem::kProperties) {
        double f_prev = 0, d_prev = 0;
        bool have_prev = false;
        for (const auto& [f, Ka] : a->second) {
          const auto it = b->second.find(f);
          if (it == b->second.end()) continue;
          const double d =
              hem::property_value(property, Ka, f) - hem::property_value(property, it->second, f);
          if (have_prev && (d > 0) != (d_prev > 0)) {
            hem::Crossing c;
            c.property = property;
            c.amplitude_a_m = a->first;
            c.amplitude_b_m = b->first;
            c.frequency_hz = f_prev + (f - f_prev) * d_prev / (d_prev - d);
            crossings.push_back(c);
          }
          f_prev = f;
          d_prev = d;
          have_prev = true;
        }
      }
    }
  }
  return crossings;
}

void BM_FindFixedPoints(benchmark::State& state) {
  const auto& points = table3_points();
  for (auto _ : state)
    benchmark::DoNotOptimize(hem::find_fixed_points(points));
  state.SetItemsProcessed(state.iterations());  // one item = the whole data set
  const auto report = hem::find_fixed_points(points);
  state.counters["points"] = static_cast<double>(points.size());
  state.counters["crossings"] = static_cast<double>(report.crossings.size());
  // Accuracy bought by the time: the worst Q crossing of the Case 1 pairs against fn.
  const double fn = hem::natural_frequency_hz(hem::preset("sample1").params);
  double worst = 0;
  for (const auto& c : report.Q.at(0).members)
    worst = std::max(worst, std::abs(c.frequency_hz - fn));
  state.counters["q_worst_error_hz"] = worst;
}
BENCHMARK(BM_FindFixedPoints)->Unit(benchmark::kMicrosecond);

void BM_FindFixedPointsPolynomialFit(benchmark::State& state) {
  const auto& points = table3_points();
  hem::FixedPointOptions options;
  options.rational_fit = false;
  for (auto _ : state)
    benchmark::DoNotOptimize(hem::find_fixed_points(points, options));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_FindFixedPointsPolynomialFit)->Unit(benchmark::kMicrosecond);

void BM_NaiveLinearCrossings(benchmark::State& state) {
  const auto& points = table3_points();
  for (auto _ : state)
    benchmark::DoNotOptimize(naive_crossings(points));
  state.SetItemsProcessed(state.iterations());
  const auto crossings = naive_crossings(points);
  state.counters["crossings"] = static_cast<double>(crossings.size());
  const double fn = hem::natural_frequency_hz(hem::preset("sample1").params);
  double worst = 0;
  for (const auto& c : crossings) {
    if (c.property == hem::Property::inphase && std::abs(c.frequency_hz - fn) < 2)
      worst = std::max(worst, std::abs(c.frequency_hz - fn));
  }
  state.counters["q_worst_error_hz"] = worst;
}
BENCHMARK(BM_NaiveLinearCrossings)->Unit(benchmark::kMicrosecond);

// The model's fixed points for the Case 1 amplitudes over 2-50 Hz (0.05 Hz scan + refinement).
void BM_PredictedFixedPoints(benchmark::State& state) {
  const auto& params = hem::preset("sample1").params;
  const std::vector<double> amplitudes{0.4e-3, 0.6e-3, 0.8e-3, 1.0e-3};
  for (auto _ : state)
    benchmark::DoNotOptimize(hem::predicted_fixed_points(params, amplitudes, 2, 50));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_PredictedFixedPoints)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  return hem::bench::run_with_comparisons(
      argc, argv,
      {{"BM_FindFixedPoints", "BM_NaiveLinearCrossings",
        "fixed points (significance, rational fit, clusters) vs naive linear crossings"},
       {"BM_FindFixedPoints", "BM_FindFixedPointsPolynomialFit",
        "rational local fit vs cubic local fit of the difference"}});
}
