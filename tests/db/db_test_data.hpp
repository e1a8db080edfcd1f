#pragma once
// Values for the hem_db tests: a sample and a run whose doubles are awkward (not short decimals,
// subnormal, huge), so that a round trip through text or float32 would show.

#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "hem_db/records.hpp"
#include "hem_db/sha256.hpp"

namespace hem::db::test {

inline NewSample awkward_sample(std::string name = "inertia-track-216") {
  NewSample sample;
  sample.name = std::move(name);
  sample.kind = MountKind::inertia_track;
  sample.notes = "line 1\nline 2, with \"quotes\" and ünïcode";
  sample.geometry.Ai_m2 = 5.69e-5;
  sample.geometry.li_m = 0.21659;
  sample.geometry.di_m = std::nextafter(7.98e-3, 1.0);
  sample.geometry.rho_kg_per_m3 = 980;
  sample.geometry.mu_pa_s = 0.1 + 0.2;  // 0.30000000000000004
  sample.effects_json = R"({"drive_point_mass":{"mr_kg":0.03}})";
  return sample;
}

// A dwell with signals of `samples` values; `index` makes each dwell different.
inline NewDwell awkward_dwell(int index, std::size_t samples) {
  NewDwell dwell;
  FrfPoint& point = dwell.point;
  point.amplitude_m = 1e-4 * (1 + index % 3) / 3.0;
  point.frequency_hz = 1 + index / 7.0;
  point.stiffness_n_per_m = {217840.0 / 3.0 + index, -1.0 / 3.0 * (index + 1)};
  point.k_uncertainty_n_per_m = std::sqrt(2.0) * (index + 1);
  if (index % 2 == 0) point.k2_uncertainty_n_per_m = std::numeric_limits<double>::denorm_min();
  point.thd = 1e-300 * (index + 1);
  point.n_periods = 32;
  if (index % 3 == 1) point.flags = {"few_periods", "drift"};
  if (index % 4 == 2) point.extra = {{"preload_n", -500.0 / 7.0}, {"temperature_c", 23.5}};
  if (samples > 0) {
    DwellSignals& signals = dwell.signals.emplace();
    signals.amplitude_m = point.amplitude_m;
    signals.frequency_hz = point.frequency_hz;
    signals.first_line = 3 + static_cast<std::size_t>(index) * samples;
    for (std::size_t i = 0; i < samples; ++i) {
      const double time_s = static_cast<double>(i) / (32 * point.frequency_hz);
      signals.time_s.push_back(time_s);
      signals.displacement_m.push_back(point.amplitude_m *
                                       std::sin(2 * std::numbers::pi * 1.1 * time_s));
      signals.force_n.push_back(1e-310 * static_cast<double>(i) + std::cos(time_s) * 1e5);
    }
  }
  return dwell;
}

inline NewRun awkward_run(int dwells, std::size_t samples, std::string file_name = "run.csv") {
  NewRun run;
  run.protocol = "paper-table3";
  run.source = RunSource::upload;
  run.format = samples > 0 ? "hem-timeseries v1" : "hem-frf v1";
  run.file_name = std::move(file_name);
  const std::string file_bytes = "# hem-timeseries v1\n" + std::to_string(dwells);
  run.file_sha256_hex = sha256_hex(file_bytes);
  run.file_size_bytes = static_cast<std::int64_t>(file_bytes.size());
  run.metadata = {{"sample", "S1"}, {"preload_n", "-500"}};
  for (int i = 0; i < dwells; ++i)
    run.dwells.push_back(awkward_dwell(i, samples));
  return run;
}

// Bit for bit (EXPECT_EQ on doubles is exact already; this also tells -0.0 from 0.0).
inline bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), 8 * a.size()) == 0;
}

}  // namespace hem::db::test
