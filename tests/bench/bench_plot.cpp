// Rendering one plot in-process, as GET /api/samples/{id}/plots/k.svg does once the sample's
// points are loaded: the fixed points of the measured curves, the model overlaid on a dense grid,
// the plot's series and the SVG text. The data are the paper's Table 3 run of sample 1 from the
// rig (174 dwells, 1 % noise); the model is the preset's. Baseline in the same run: serialising
// the same points to JSON, as GET /api/samples/{id}/frf does. Target: <= 2 ms per plot.

#include <benchmark/benchmark.h>

#include <vector>

#include "bench_compare.hpp"
#include "hem/fixed_points/fixed_points.hpp"
#include "hem/measurement/rig.hpp"
#include "hem/measurement/signal.hpp"
#include "hem/model/presets.hpp"
#include "hem_server/core_json.hpp"
#include "hem_server/property_plot.hpp"
#include "hem_server/svg_plot.hpp"

namespace {

const hem::MountParams& params() {
  return hem::preset("sample1").params;
}

const std::vector<hem::FrfPoint>& table3_points() {
  static const std::vector<hem::FrfPoint> points = [] {
    hem::RigOptions options;
    options.noise_rel = 0.01;
    options.seed = 1;
    const auto run = hem::run_rig(params(), hem::protocol("paper-table3"), options);
    return hem::estimate_frf(run.dwells);
  }();
  return points;
}

// Everything the plot handler does after reading the store.
void BM_PlotSvg(benchmark::State& state) {
  const auto& points = table3_points();
  std::size_t bytes = 0;
  for (auto _ : state) {
    const hem::FixedPointReport fixed = hem::find_fixed_points(points);
    const std::vector<hem::FrfPoint> model = hem::server::model_overlay(params(), points);
    hem::server::PropertyPlotInput input;
    input.property = hem::Property::inphase;
    input.title = "sample 1 (inertia-track-216)";
    input.measured = points;
    input.model = model;
    input.fixed_points = &fixed;
    const std::string svg = hem::server::render_svg(hem::server::property_plot_spec(input));
    bytes = svg.size();
    benchmark::DoNotOptimize(svg.data());
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["svg_bytes"] = static_cast<double>(bytes);
  state.counters["points"] = static_cast<double>(points.size());
}

// The parts of it: the fixed points alone, and drawing alone (fixed points and model given).
void BM_PlotFixedPoints(benchmark::State& state) {
  const auto& points = table3_points();
  for (auto _ : state)
    benchmark::DoNotOptimize(hem::find_fixed_points(points));
  state.SetItemsProcessed(state.iterations());
}

void BM_PlotDrawOnly(benchmark::State& state) {
  const auto& points = table3_points();
  const hem::FixedPointReport fixed = hem::find_fixed_points(points);
  const std::vector<hem::FrfPoint> model = hem::server::model_overlay(params(), points);
  hem::server::PropertyPlotInput input;
  input.property = hem::Property::inphase;
  input.title = "sample 1 (inertia-track-216)";
  input.measured = points;
  input.model = model;
  input.fixed_points = &fixed;
  for (auto _ : state) {
    const std::string svg = hem::server::render_svg(hem::server::property_plot_spec(input));
    benchmark::DoNotOptimize(svg.data());
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["model_points"] = static_cast<double>(model.size());
}

// Baseline: the same points as the JSON of GET /api/samples/{id}/frf.
void BM_FrfJson(benchmark::State& state) {
  const auto& points = table3_points();
  std::size_t bytes = 0;
  for (auto _ : state) {
    const std::string json =
        nlohmann::json{{"points", hem::server::frf_points_to_json(points)}}.dump();
    bytes = json.size();
    benchmark::DoNotOptimize(json.data());
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["json_bytes"] = static_cast<double>(bytes);
}

BENCHMARK(BM_PlotSvg)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PlotFixedPoints)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PlotDrawOnly)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_FrfJson)->Unit(benchmark::kMicrosecond);

}  // namespace

int main(int argc, char** argv) {
  return hem::bench::run_with_comparisons(
      argc, argv,
      {{"BM_PlotSvg", "BM_FrfJson",
        "one plot k.svg (fixed points, model, 174 points) vs the points as JSON"},
       {"BM_PlotDrawOnly", "BM_FrfJson", "drawing it alone (fixed points given) vs JSON"}});
}
