// 003_lab_scale.sql on a database written before it: the run counts and last changes it keeps
// in columns are the ones the list computed, every stored time reads back bit for bit, now
// packed, and nothing that referenced a dwell is lost to the table's rebuild.

#include <gtest/gtest.h>

#include "db_test_data.hpp"
#include "hem_db/migrations.hpp"
#include "hem_db/signal_blob.hpp"
#include "hem_db/store.hpp"
#include "hem_test.hpp"

using hem::db::Connection;
using hem::db::Store;
using hem::db::test::same_bits;

namespace {

std::int64_t count(Connection& connection, const std::string& sql) {
  auto statement = connection.prepare(sql);
  statement.step();
  return statement.column_int64(0);
}

// A version 2 database, written with SQL as hem wrote it then: two samples, one with a run of
// three dwells (float64 times, one dwell with an extra column), an identification and a
// diagnosis later than the run.
std::vector<std::vector<double>> write_version_2(const std::filesystem::path& path) {
  Connection connection(path);
  EXPECT_EQ(hem::db::migrate(connection, hem::db::embedded_migrations().first(2)), 2);
  connection.execute(
      "INSERT INTO samples (id, name, kind, created_at_unix_ms, updated_at_unix_ms) VALUES "
      "(1, 'Track Mount A', 'inertia_track', 1000, 1500), (2, 'rubber part', 'rubber', 2000, "
      "2000);"
      "INSERT INTO runs (id, sample_id, source, file_sha256, file_size_bytes, created_at_unix_ms) "
      "VALUES (1, 1, 'upload', '" +
      std::string(64, 'a') +
      "', 10, 3000);"
      "INSERT INTO identifications (sample_id, method, result_json, created_at_unix_ms) VALUES "
      "(1, 'pim', '{}', 4000);"
      "INSERT INTO diagnoses (sample_id, cause, result_json, created_at_unix_ms) VALUES "
      "(1, 'none', '{}', 5000);");
  auto insert = connection.prepare(
      "INSERT INTO dwells (id, run_id, position, amplitude_m, frequency_hz, k_n_per_m, "
      "k2_n_per_m, sample_count, time_s, displacement_m, force_n) "
      "VALUES (?, 1, ?, 1e-4, 20, 2e5, 3e4, ?, ?, ?, ?)");
  std::vector<std::vector<double>> times;
  for (int d = 0; d < 3; ++d) {
    const auto dwell = hem::db::test::awkward_dwell(d, 64 + static_cast<std::size_t>(d));
    std::vector<double> t = dwell.signals->time_s;
    if (d == 2) t[5] = std::nextafter(t[5], 1.0);  // an irregular clock packs too
    insert.reset();
    insert.bind_int64(1, d + 1)
        .bind_int64(2, d)
        .bind_int64(3, static_cast<std::int64_t>(t.size()))
        .bind_blob(4, hem::db::encode_float64_le(t))
        .bind_blob(5, hem::db::encode_float64_le(dwell.signals->displacement_m))
        .bind_blob(6, hem::db::encode_float64_le(dwell.signals->force_n));
    insert.run();
    times.push_back(t);
  }
  connection.execute("INSERT INTO dwell_extras (dwell_id, name, value) VALUES (2, 'preload_n', 7)");
  return times;
}

}  // namespace

TEST(LabScaleMigration, KeepsEverythingAndPacksTheTimes) {
  const auto path = hem::test::scratch_dir() / "hem.sqlite";
  const auto times = write_version_2(path);

  Store store(path);  // migrates to the latest version
  Connection& connection = store.connection();
  EXPECT_EQ(hem::db::schema_version(connection), hem::db::embedded_migrations().back().version);
  // The rebuild of dwells ran with foreign keys off: the extra that references dwell 2 is kept.
  EXPECT_EQ(count(connection, "SELECT COUNT(*) FROM dwell_extras"), 1);
  EXPECT_EQ(count(connection, "PRAGMA foreign_keys"), 1);  // and they are on again
  EXPECT_EQ(count(connection,
                  "SELECT COUNT(*) FROM dwells WHERE time_s IS NULL AND "
                  "time_s_packed IS NOT NULL"),
            3);

  const auto run = store.run(1, hem::db::SignalsWanted::include);
  ASSERT_EQ(run.dwells.size(), 3u);
  for (std::size_t d = 0; d < 3; ++d)
    EXPECT_TRUE(same_bits(run.dwells[d].signals->time_s, times[d])) << "dwell " << d;
  EXPECT_EQ(run.dwells[1].point.extra.at("preload_n"), 7);

  // The list's columns are what its subqueries gave: a run, and the diagnosis the last change.
  const auto samples = store.list_samples();
  ASSERT_EQ(samples.size(), 2u);
  EXPECT_EQ(samples[0].run_count, 1);
  EXPECT_EQ(samples[0].last_change_at.time_since_epoch().count(), 5000);
  EXPECT_EQ(samples[1].run_count, 0);
  EXPECT_EQ(samples[1].last_change_at.time_since_epoch().count(), 2000);

  // The names written before the migration are in the search index.
  hem::db::SampleQuery query;
  query.name_contains = "MOUNT";
  EXPECT_EQ(store.list_samples(query).total, 1);
}

TEST(LabScaleMigration, NewRunsStoreTheirTimesPackedAndReadThemBackExactly) {
  Store store(hem::test::scratch_dir() / "hem.sqlite");
  const auto sample = store.create_sample(hem::db::test::awkward_sample());
  const auto new_run = hem::db::test::awkward_run(4, 1024);
  const auto summary = store.add_run(sample.id, new_run);
  const auto run = store.run(summary.id, hem::db::SignalsWanted::include);
  for (std::size_t d = 0; d < new_run.dwells.size(); ++d) {
    const auto& stored = *run.dwells[d].signals;
    const auto& given = *new_run.dwells[d].signals;
    EXPECT_TRUE(same_bits(stored.time_s, given.time_s));
    EXPECT_TRUE(same_bits(stored.displacement_m, given.displacement_m));
    EXPECT_TRUE(same_bits(stored.force_n, given.force_n));
  }
  // 8 bytes a sample of displacement and force, about 1 of time (was 8): 17.x kB a dwell.
  const double bytes_per_dwell =
      static_cast<double>(count(store.connection(),
                                "SELECT SUM(length(time_s_packed) + length(displacement_m) + "
                                "length(force_n)) FROM dwells")) /
      4.0;
  EXPECT_LT(bytes_per_dwell, 16 * 1024 + 1.2 * 1024);
  EXPECT_GT(bytes_per_dwell, 16 * 1024);
}

TEST(LabScaleMigration, RunCountAndLastChangeFollowEveryWrite) {
  Store store(hem::test::scratch_dir() / "hem.sqlite");
  const auto sample = store.create_sample(hem::db::test::awkward_sample());
  const auto list = [&] { return store.list_samples().front(); };
  EXPECT_EQ(list().run_count, 0);
  EXPECT_EQ(list().last_change_at, sample.created_at);
  const auto run = store.add_run(sample.id, hem::db::test::awkward_run(2, 0));
  EXPECT_EQ(list().run_count, 1);
  EXPECT_EQ(list().last_change_at, run.created_at);
  store.add_run(sample.id, hem::db::test::awkward_run(1, 0, "second.csv"));
  EXPECT_EQ(list().run_count, 2);
  const auto diagnosis = store.add_diagnosis(sample.id, {"none", "{}", std::nullopt});
  EXPECT_EQ(list().last_change_at, diagnosis.created_at);
  hem::db::SamplePatch patch;
  patch.name = "renamed mount";
  const auto updated = store.update_sample(sample.id, patch);
  EXPECT_EQ(list().last_change_at, updated.updated_at);
  // The rename is in the search index, the old name no longer.
  hem::db::SampleQuery query;
  query.name_contains = "renamed";
  EXPECT_EQ(store.list_samples(query).total, 1);
  query.name_contains = "inertia-track";
  EXPECT_EQ(store.list_samples(query).total, 0);
  store.delete_sample(sample.id);
  query.name_contains = "renamed";
  EXPECT_EQ(store.list_samples(query).total, 0);
}
