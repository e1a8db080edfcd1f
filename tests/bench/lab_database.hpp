#pragma once
// A lab's years in one hem database, made for bench_lab: the demo database (the paper's Table 2
// from the virtual rig, as `hem serve` seeds it) grown to `samples` samples and `runs` runs over
// ten years. Each grown run is a copy of one of the demo's runs' dynamic-stiffness points (174
// dwells of Table 3, or Case 1 and 2 for the decoupler samples) under a new sample, without the
// time signals: the lists, a sample's page, its FRF and its plots read no signals, and 10^4
// Table 3 runs with them would take 29 GB (docs/architecture.md has the storage per run).
// Names are a lab's: a project, a date, a serial, the configuration.
//
// Written with SQL through hem's own schema (the Store migrates the file first), in one
// transaction: 10^5 samples and 1.7 million dwells in about a minute on 2 cores. The file is
// kept and reused by the next run while its name (version and sizes) matches.

#include <cstdint>
#include <filesystem>
#include <string>

#include "hem_db/store.hpp"
#include "hem_db/transaction.hpp"

namespace hem::bench {

struct LabSize {
  std::int64_t samples = 100'000;
  std::int64_t runs = 10'000;
};

// Adds the samples and runs to the demo's, in one transaction.
inline void grow(db::Connection& c, LabSize size) {
  db::Transaction transaction(c);
  // The demo's samples that have a run, and that run: the templates of the grown ones.
  std::vector<std::pair<std::int64_t, std::int64_t>> templates;  // sample, run
  {
    auto rows =
        c.prepare("SELECT sample_id, MIN(id) FROM runs GROUP BY sample_id ORDER BY sample_id");
    while (rows.step())
      templates.emplace_back(rows.column_int64(0), rows.column_int64(1));
  }
  const std::int64_t demo_samples = static_cast<std::int64_t>(templates.size());
  const std::int64_t ten_years_ms = 10LL * 365 * 24 * 3600 * 1000;
  const std::int64_t start_ms = 1'482'000'000'000;  // December 2016
  const char* const projects[] = {"EV-platform", "C-segment", "truck cab", "SUV front", "hybrid"};

  auto new_sample = c.prepare(
      "INSERT INTO samples (name, kind, notes, Ai_m2, li_m, di_m, rho_kg_per_m3, mu_pa_s, "
      "effects_json, created_at_unix_ms, updated_at_unix_ms) "
      "SELECT ?, kind, notes, Ai_m2, li_m, di_m, rho_kg_per_m3, mu_pa_s, '', ?, ? "
      "FROM samples WHERE id = ?");
  auto template_name = c.prepare("SELECT name FROM samples WHERE id = ?");
  auto new_run = c.prepare(
      "INSERT INTO runs (sample_id, protocol, source, format, file_name, file_sha256, "
      "file_size_bytes, created_at_unix_ms) SELECT ?, protocol, source, 'hem-frf v1', ?, "
      "file_sha256, file_size_bytes, ? FROM runs WHERE id = ?");
  auto copy_dwells = c.prepare(
      "INSERT INTO dwells (run_id, position, amplitude_m, frequency_hz, k_n_per_m, k2_n_per_m, "
      "k_uncertainty_n_per_m, k2_uncertainty_n_per_m, thd, n_periods, flags, first_line) "
      "SELECT ?, position, amplitude_m, frequency_hz, k_n_per_m * ?, k2_n_per_m * ?, "
      "k_uncertainty_n_per_m, k2_uncertainty_n_per_m, thd, n_periods, flags, first_line "
      "FROM dwells WHERE run_id = ?");
  const std::int64_t grown = size.samples - demo_samples;
  const std::int64_t run_every =
      std::max<std::int64_t>(1, grown / std::max<std::int64_t>(1, size.runs));
  for (std::int64_t i = 0; i < grown; ++i) {
    const auto& [template_sample, template_run] =
        templates[static_cast<std::size_t>(i % demo_samples)];
    template_name.reset();
    template_name.bind_int64(1, template_sample);
    template_name.step();
    std::string configuration = template_name.column_text(0);
    configuration = configuration.substr(configuration.find('('));  // "(inertia-track-216)"
    const std::int64_t created = start_ms + ten_years_ms * i / grown;
    char serial[16];
    std::snprintf(serial, sizeof serial, "#%06lld", static_cast<long long>(i));
    const std::string name = std::string(projects[i % 5]) + " " + serial + " " + configuration;
    new_sample.reset();
    new_sample.bind_text(1, name)
        .bind_int64(2, created)
        .bind_int64(3, created)
        .bind_int64(4, template_sample);
    new_sample.run();
    if (i % run_every != 0 || i / run_every >= size.runs) continue;
    const std::int64_t sample_id = c.last_insert_rowid();
    new_run.reset();
    new_run.bind_int64(1, sample_id)
        .bind_text(2, "rig-" + std::to_string(i) + ".csv")
        .bind_int64(3, created + 3'600'000)
        .bind_int64(4, template_run);
    new_run.run();
    const double scale = 1.0 + 0.02 * static_cast<double>(i % 11 - 5) / 5.0;  // part scatter
    copy_dwells.reset();
    copy_dwells.bind_int64(1, c.last_insert_rowid())
        .bind_double(2, scale)
        .bind_double(3, scale)
        .bind_int64(4, template_run);
    copy_dwells.run();
  }
  transaction.commit();
}

// The demo database at `demo` copied to `lab` and grown.
inline void grow_demo_into_lab(const std::filesystem::path& demo, const std::filesystem::path& lab,
                               LabSize size) {
  std::filesystem::remove(lab);
  std::filesystem::copy_file(demo, lab);
  db::Store store(lab);
  db::Connection& c = store.connection();
  grow(c, size);
  c.execute("PRAGMA wal_checkpoint(TRUNCATE)");  // the statements are gone: a file on its own
}
}  // namespace hem::bench
