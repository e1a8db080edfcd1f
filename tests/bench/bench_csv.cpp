// Parse throughput of hem-timeseries v1: the streaming reader against the obvious
// std::getline + std::stod parser, on the same ~50 MB text held in memory (so the numbers
// measure parsing, not the disk).

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstddef>
#include <sstream>
#include <streambuf>
#include <string>
#include <string_view>
#include <vector>

#include "hem/io/frf_csv.hpp"
#include "hem/io/timeseries_csv.hpp"
#include "hem/measurement/measurement.hpp"
#include "hem/support/units.hpp"

namespace {

// What `hem rig` writes: dwells of 32 periods × 32 points, full-precision signals.
const std::string& timeseries_text() {
  static const std::string text = [] {
    constexpr std::size_t kTargetBytes = std::size_t{50} << 20;
    std::ostringstream out;
    hem::write_timeseries_csv_header(out, {.metadata = {{"sample", "bench"}}});
    for (int dwell_index = 0; out.tellp() < static_cast<std::streamoff>(kTargetBytes);
         ++dwell_index) {
      hem::DwellSignals dwell;
      dwell.amplitude_m = 1e-4 * (1 + dwell_index % 10);
      dwell.frequency_hz = 1 + 0.5 * dwell_index;
      for (int i = 0; i < 32 * 32; ++i) {
        const double time_s = i / (32 * dwell.frequency_hz);
        const double phase = hem::units::hz_to_rad_per_s(dwell.frequency_hz) * time_s;
        dwell.time_s.push_back(time_s);
        dwell.displacement_m.push_back(dwell.amplitude_m * std::sin(phase));
        dwell.force_n.push_back(2e5 * dwell.amplitude_m * std::sin(phase + 0.3) + 1e-3 * i);
      }
      hem::write_timeseries_csv_dwell(out, dwell);
    }
    return out.str();
  }();
  return text;
}

// An istream over text already in memory, without copying it.
class MemoryBuffer : public std::streambuf {
 public:
  explicit MemoryBuffer(std::string_view text) {
    char* begin = const_cast<char*>(text.data());  // read only: no put area is set
    setg(begin, begin, begin + text.size());
  }
};

void BM_StreamTimeseriesCsv(benchmark::State& state) {
  const std::string& text = timeseries_text();
  std::size_t samples = 0;
  for (auto _ : state) {
    MemoryBuffer buffer(text);
    std::istream in(&buffer);
    samples = 0;
    hem::stream_timeseries_csv(in, [&](hem::DwellSignals&& dwell) {
      samples += dwell.time_s.size();
      benchmark::DoNotOptimize(dwell.force_n.data());
    });
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * text.size()));
  state.counters["samples"] = static_cast<double>(samples);
}

// The baseline: what one writes first. Lines by std::getline, fields by find(','), numbers by
// std::stod, the same dwell grouping and mm -> m conversion; no validation beyond stod's.
void BM_NaiveGetlineStod(benchmark::State& state) {
  const std::string& text = timeseries_text();
  std::size_t samples = 0;
  for (auto _ : state) {
    MemoryBuffer buffer(text);
    std::istream in(&buffer);
    samples = 0;
    std::string line;
    bool header_seen = false;
    hem::DwellSignals dwell;
    std::vector<double> fields;
    const auto finish = [&] {
      samples += dwell.time_s.size();
      benchmark::DoNotOptimize(dwell.force_n.data());
      dwell = hem::DwellSignals{};
    };
    while (std::getline(in, line)) {
      if (line.empty() || line[0] == '#') continue;
      if (!header_seen) {  // the column order is known here: the baseline does not look
        header_seen = true;
        continue;
      }
      fields.clear();
      std::size_t start = 0;
      for (;;) {
        const std::size_t comma = line.find(',', start);
        fields.push_back(std::stod(line.substr(start, comma - start)));
        if (comma == std::string::npos) break;
        start = comma + 1;
      }
      const double amplitude_m = hem::units::mm_to_m(fields[0]);
      if (amplitude_m != dwell.amplitude_m || fields[1] != dwell.frequency_hz) {
        if (!dwell.time_s.empty()) finish();
        dwell.amplitude_m = amplitude_m;
        dwell.frequency_hz = fields[1];
      }
      dwell.time_s.push_back(fields[2]);
      dwell.displacement_m.push_back(hem::units::mm_to_m(fields[3]));
      dwell.force_n.push_back(fields[4]);
    }
    if (!dwell.time_s.empty()) finish();
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * text.size()));
  state.counters["samples"] = static_cast<double>(samples);
}

void BM_WriteTimeseriesCsv(benchmark::State& state) {
  hem::DwellSignals dwell;
  dwell.amplitude_m = 1e-3;
  dwell.frequency_hz = 10;
  for (int i = 0; i < 32 * 32; ++i) {
    dwell.time_s.push_back(i / 320.0);
    dwell.displacement_m.push_back(1e-3 * std::sin(i * 0.196));
    dwell.force_n.push_back(200 * std::sin(i * 0.196 + 0.3));
  }
  std::size_t bytes = 0;
  for (auto _ : state) {
    std::ostringstream out;
    hem::write_timeseries_csv_dwell(out, dwell);
    bytes += out.str().size();
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(bytes));
}

BENCHMARK(BM_StreamTimeseriesCsv)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_NaiveGetlineStod)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_WriteTimeseriesCsv)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
