// Storage of a paper-table3 run (174 dwells × 1024 samples, time signals included) and reading
// a sample's FRF points back. Baselines in the same run: the obvious one-row-per-sample schema
// for the signals, and reading the run with its signals.

#include <benchmark/benchmark.h>

#include <unistd.h>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>

#include "bench_compare.hpp"
#include "hem_db/sha256.hpp"
#include "hem_db/store.hpp"
#include "hem_db/transaction.hpp"

namespace {

constexpr int kDwells = 174;
constexpr int kSamplesPerDwell = 32 * 32;

const hem::db::NewRun& table3_run() {
  static const hem::db::NewRun run = [] {
    hem::db::NewRun r;
    r.protocol = "paper-table3";
    r.format = "hem-timeseries v1";
    r.file_name = "table3.csv";
    r.file_sha256_hex = hem::db::sha256_hex("table3");
    for (int d = 0; d < kDwells; ++d) {
      hem::db::NewDwell dwell;
      dwell.point.amplitude_m = 1e-4 * (1 + d % 6);
      dwell.point.frequency_hz = 1 + d / 6;
      dwell.point.stiffness_n_per_m = {2e5 + d, 8e4 - d};
      dwell.point.n_periods = 32;
      auto& signals = dwell.signals.emplace();
      signals.amplitude_m = dwell.point.amplitude_m;
      signals.frequency_hz = dwell.point.frequency_hz;
      for (int i = 0; i < kSamplesPerDwell; ++i) {
        const double t = i / (32.0 * signals.frequency_hz);
        const double phase = 2 * std::numbers::pi * signals.frequency_hz * t;
        signals.time_s.push_back(t);
        signals.displacement_m.push_back(signals.amplitude_m * std::sin(phase));
        signals.force_n.push_back(2e5 * signals.amplitude_m * std::sin(phase + 0.3));
      }
      r.dwells.push_back(std::move(dwell));
    }
    return r;
  }();
  return run;
}

// A fresh database file per benchmark, removed at the end.
struct ScratchDatabase {
  std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("hem_bench_db_" + std::to_string(::getpid()));
  std::filesystem::path path = dir / "bench.sqlite";
  ScratchDatabase() {
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
  }
  ~ScratchDatabase() { std::filesystem::remove_all(dir); }
};

void BM_AddRunBlobSignals(benchmark::State& state) {
  ScratchDatabase scratch;
  hem::db::Store store(scratch.path);
  const auto sample_id = store
                             .create_sample({.name = "bench",
                                             .kind = hem::MountKind::inertia_track,
                                             .notes = "",
                                             .geometry = {},
                                             .effects_json = ""})
                             .id;
  for (auto _ : state)
    benchmark::DoNotOptimize(store.add_run(sample_id, table3_run()));
  state.SetItemsProcessed(state.iterations() * kDwells);
}
BENCHMARK(BM_AddRunBlobSignals)->Unit(benchmark::kMillisecond);

// The same signals as one row per sample (dwell, index, t, y, F), in one transaction.
void BM_AddRunRowPerSampleBaseline(benchmark::State& state) {
  ScratchDatabase scratch;
  hem::db::Connection connection(scratch.path);
  connection.execute(
      "CREATE TABLE signal_rows (dwell INTEGER, i INTEGER, time_s REAL, displacement_m REAL, "
      "force_n REAL, PRIMARY KEY (dwell, i))");
  int run = 0;
  for (auto _ : state) {
    hem::db::Transaction transaction(connection);
    auto insert = connection.prepare("INSERT INTO signal_rows VALUES (?, ?, ?, ?, ?)");
    for (int d = 0; d < kDwells; ++d) {
      const auto& signals = *table3_run().dwells[static_cast<std::size_t>(d)].signals;
      for (std::size_t i = 0; i < signals.time_s.size(); ++i) {
        insert.reset();
        insert.bind_int64(1, run * kDwells + d)
            .bind_int64(2, static_cast<std::int64_t>(i))
            .bind_double(3, signals.time_s[i])
            .bind_double(4, signals.displacement_m[i])
            .bind_double(5, signals.force_n[i]);
        insert.run();
      }
    }
    transaction.commit();
    ++run;
  }
  state.SetItemsProcessed(state.iterations() * kDwells);
}
BENCHMARK(BM_AddRunRowPerSampleBaseline)->Unit(benchmark::kMillisecond);

struct StoredTable3 {
  ScratchDatabase scratch;
  hem::db::Store store{scratch.path};
  hem::db::Id sample_id = 0;
  hem::db::Id run_id = 0;
  StoredTable3() {
    sample_id = store
                    .create_sample({.name = "bench",
                                    .kind = hem::MountKind::inertia_track,
                                    .notes = "",
                                    .geometry = {},
                                    .effects_json = ""})
                    .id;
    run_id = store.add_run(sample_id, table3_run()).id;
  }
};

void BM_FrfPointsOfSample(benchmark::State& state) {
  StoredTable3 stored;
  for (auto _ : state)
    benchmark::DoNotOptimize(stored.store.frf_points_of_sample(stored.sample_id));
  state.SetItemsProcessed(state.iterations() * kDwells);
}
BENCHMARK(BM_FrfPointsOfSample)->Unit(benchmark::kMicrosecond);

void BM_RunWithSignalsBaseline(benchmark::State& state) {
  StoredTable3 stored;
  for (auto _ : state)
    benchmark::DoNotOptimize(stored.store.run(stored.run_id, hem::db::SignalsWanted::include));
  state.SetItemsProcessed(state.iterations() * kDwells);
}
BENCHMARK(BM_RunWithSignalsBaseline)->Unit(benchmark::kMicrosecond);

}  // namespace

int main(int argc, char** argv) {
  return hem::bench::run_with_comparisons(
      argc, argv,
      {{"BM_AddRunBlobSignals", "BM_AddRunRowPerSampleBaseline",
        "storing a table-3 run: float64 BLOBs vs one row per sample"},
       {"BM_FrfPointsOfSample", "BM_RunWithSignalsBaseline",
        "reading 174 FRF points vs the run with its signals"}});
}
