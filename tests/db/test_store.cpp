// The repository: round trips of every entity (exact doubles, exact signals), one transaction per
// upload, cascading deletes, names stored verbatim, NotFound, and reopening.

#include "hem_db/store.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <string>

#include "db_test_data.hpp"
#include "hem/model/params.hpp"
#include "hem_db/error.hpp"
#include "hem_test.hpp"

namespace {

using hem::db::Id;
using hem::db::Store;
using namespace hem::db::test;

std::int64_t count(Store& store, const std::string& table) {
  auto statement = store.connection().prepare("SELECT COUNT(*) FROM " + table);
  statement.step();
  return statement.column_int64(0);
}

std::map<std::string, std::int64_t> all_counts(Store& store) {
  std::map<std::string, std::int64_t> counts;
  for (const auto* table : {"samples", "runs", "run_metadata", "dwells", "dwell_extras",
                            "identifications", "models", "diagnoses"})
    counts[table] = count(store, table);
  return counts;
}

void expect_same_point(const hem::FrfPoint& actual, const hem::FrfPoint& expected) {
  EXPECT_EQ(actual.amplitude_m, expected.amplitude_m);
  EXPECT_EQ(actual.frequency_hz, expected.frequency_hz);
  EXPECT_EQ(actual.stiffness_n_per_m, expected.stiffness_n_per_m);
  EXPECT_EQ(actual.k_uncertainty_n_per_m, expected.k_uncertainty_n_per_m);
  EXPECT_EQ(actual.k2_uncertainty_n_per_m, expected.k2_uncertainty_n_per_m);
  EXPECT_EQ(actual.thd, expected.thd);
  EXPECT_EQ(actual.n_periods, expected.n_periods);
  EXPECT_EQ(actual.flags, expected.flags);
  EXPECT_EQ(actual.extra, expected.extra);
}

void expect_same_geometry(const hem::PartialMountParams& actual,
                          const hem::PartialMountParams& expected) {
  for (const auto key : hem::params_keys())
    EXPECT_EQ(hem::field_by_key(actual, key), hem::field_by_key(expected, key)) << key;
}

void expect_same_run(const hem::db::Run& run, const hem::db::NewRun& expected) {
  EXPECT_EQ(run.summary.protocol, expected.protocol);
  EXPECT_EQ(run.summary.source, expected.source);
  EXPECT_EQ(run.summary.format, expected.format);
  EXPECT_EQ(run.summary.file_name, expected.file_name);
  EXPECT_EQ(run.summary.file_sha256_hex, expected.file_sha256_hex);
  EXPECT_EQ(run.summary.file_size_bytes, expected.file_size_bytes);
  EXPECT_EQ(run.summary.metadata, expected.metadata);
  ASSERT_EQ(run.dwells.size(), expected.dwells.size());
  EXPECT_EQ(run.summary.dwell_count, static_cast<std::int64_t>(expected.dwells.size()));
  for (std::size_t i = 0; i < run.dwells.size(); ++i) {
    SCOPED_TRACE("dwell " + std::to_string(i));
    const auto& dwell = run.dwells[i];
    EXPECT_EQ(dwell.position, static_cast<std::int64_t>(i));
    expect_same_point(dwell.point, expected.dwells[i].point);
    const auto& signals = expected.dwells[i].signals;
    ASSERT_EQ(dwell.signals.has_value(), signals.has_value());
    if (!signals) continue;
    EXPECT_EQ(dwell.sample_count, signals->time_s.size());
    EXPECT_EQ(dwell.signals->amplitude_m, signals->amplitude_m);
    EXPECT_EQ(dwell.signals->frequency_hz, signals->frequency_hz);
    EXPECT_EQ(dwell.signals->first_line, signals->first_line);
    EXPECT_TRUE(same_bits(dwell.signals->time_s, signals->time_s));
    EXPECT_TRUE(same_bits(dwell.signals->displacement_m, signals->displacement_m));
    EXPECT_TRUE(same_bits(dwell.signals->force_n, signals->force_n));
  }
}

TEST(Store, SampleRoundTripWithEveryGeometryField) {
  Store store(hem::test::scratch_dir() / "hem.sqlite");
  auto new_sample = awkward_sample();
  new_sample.kind = hem::MountKind::track_decoupler_plate;
  double value = 1.0 / 7.0;
  for (const auto key : hem::params_keys())  // every hem-params field has its column
    hem::field_by_key(new_sample.geometry, key) = value *= 3.3;
  const auto created = store.create_sample(new_sample);
  const auto read = store.sample(created.id);
  EXPECT_EQ(read.id, created.id);
  EXPECT_EQ(read.name, new_sample.name);
  EXPECT_EQ(read.kind, new_sample.kind);
  EXPECT_EQ(read.notes, new_sample.notes);
  expect_same_geometry(read.geometry, new_sample.geometry);
  EXPECT_EQ(read.effects_json, new_sample.effects_json);
  EXPECT_EQ(read.created_at, created.created_at);
  EXPECT_EQ(read.updated_at, created.updated_at);
}

TEST(Store, SampleRefusesWhatItCannotStoreFaithfully) {
  Store store(hem::test::scratch_dir() / "hem.sqlite");
  auto nan_geometry = awkward_sample();
  nan_geometry.geometry.li_m = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(hem::test::contains(
      hem::test::invalid_input_message([&] { store.create_sample(nan_geometry); }), "li_m"));
  auto with_effects = awkward_sample();
  with_effects.geometry.effects.drive_point_mass = hem::DrivePointMass{0.03};
  EXPECT_TRUE(hem::test::contains(
      hem::test::invalid_input_message([&] { store.create_sample(with_effects); }),
      "effects_json"));
  EXPECT_TRUE(hem::test::contains(
      hem::test::invalid_input_message([&] { store.create_sample(awkward_sample("")); }),
      "CHECK constraint failed"));
  EXPECT_EQ(count(store, "samples"), 0);
}

TEST(Store, SampleListHasRunCountAndLastChange) {
  Store store(hem::test::scratch_dir() / "hem.sqlite");
  const auto first = store.create_sample(awkward_sample("first"));
  const auto second = store.create_sample(awkward_sample("second"));
  store.add_run(first.id, awkward_run(2, 0));
  const auto last_run = store.add_run(first.id, awkward_run(1, 0));
  const auto list = store.list_samples();
  ASSERT_EQ(list.size(), 2U);
  EXPECT_EQ(list[0].sample.id, first.id);
  EXPECT_EQ(list[0].sample.name, "first");
  EXPECT_EQ(list[0].run_count, 2);
  EXPECT_EQ(list[0].last_change_at, last_run.created_at);
  EXPECT_EQ(list[1].sample.id, second.id);
  EXPECT_EQ(list[1].run_count, 0);
  EXPECT_EQ(list[1].last_change_at, second.updated_at);
}

TEST(Store, UpdateChangesOnlyWhatIsGiven) {
  Store store(hem::test::scratch_dir() / "hem.sqlite");
  const auto created = store.create_sample(awkward_sample());
  hem::db::SamplePatch patch;
  patch.notes = "re-measured";
  patch.geometry.li_m = 0.25;
  patch.geometry_keys_to_clear = {"mu_pa_s"};
  const auto updated = store.update_sample(created.id, patch);
  const auto read = store.sample(created.id);
  EXPECT_EQ(read.name, created.name);
  EXPECT_EQ(read.kind, created.kind);
  EXPECT_EQ(read.notes, "re-measured");
  EXPECT_EQ(read.geometry.li_m, 0.25);
  EXPECT_EQ(read.geometry.mu_pa_s, std::nullopt);
  EXPECT_EQ(read.geometry.Ai_m2, created.geometry.Ai_m2);
  EXPECT_EQ(read.geometry.di_m, created.geometry.di_m);
  EXPECT_EQ(read.effects_json, created.effects_json);
  EXPECT_EQ(read.created_at, created.created_at);
  EXPECT_EQ(read.updated_at, updated.updated_at);
  EXPECT_GE(read.updated_at, created.updated_at);

  hem::db::SamplePatch bad_key;
  bad_key.geometry_keys_to_clear = {"no_such_key"};
  EXPECT_THROW(store.update_sample(created.id, bad_key), hem::InvalidInput);
  hem::db::SamplePatch empty_name;
  empty_name.name = "";
  EXPECT_THROW(store.update_sample(created.id, empty_name), hem::InvalidInput);
  EXPECT_EQ(store.sample(created.id).name, created.name);
}

TEST(Store, RunRoundTripWithExactSignals) {
  Store store(hem::test::scratch_dir() / "hem.sqlite");
  const auto sample = store.create_sample(awkward_sample());
  const auto new_run = awkward_run(5, 64);
  const auto summary = store.add_run(sample.id, new_run);
  EXPECT_EQ(summary.sample_id, sample.id);
  EXPECT_EQ(summary.dwell_count, 5);

  const auto with_signals = store.run(summary.id, hem::db::SignalsWanted::include);
  EXPECT_EQ(with_signals.summary.id, summary.id);
  EXPECT_EQ(with_signals.summary.created_at, summary.created_at);
  expect_same_run(with_signals, new_run);

  const auto without = store.run(summary.id);
  ASSERT_EQ(without.dwells.size(), 5U);
  for (const auto& dwell : without.dwells) {
    EXPECT_FALSE(dwell.signals.has_value());
    EXPECT_EQ(dwell.sample_count, 64U);
  }

  const auto runs = store.runs_of_sample(sample.id);
  ASSERT_EQ(runs.size(), 1U);
  EXPECT_EQ(runs[0].id, summary.id);
  EXPECT_EQ(runs[0].metadata, new_run.metadata);
  EXPECT_EQ(runs[0].dwell_count, 5);
}

TEST(Store, FrfPointsOfASampleAcrossRuns) {
  Store store(hem::test::scratch_dir() / "hem.sqlite");
  const auto sample = store.create_sample(awkward_sample());
  const auto other = store.create_sample(awkward_sample("other"));
  const auto time_signals = awkward_run(4, 16);
  auto frf_only = awkward_run(3, 0, "points.csv");
  frf_only.source = hem::db::RunSource::rig;
  store.add_run(sample.id, time_signals);
  store.add_run(other.id, awkward_run(2, 0));
  store.add_run(sample.id, frf_only);
  const auto points = store.frf_points_of_sample(sample.id);
  ASSERT_EQ(points.size(), 7U);
  for (std::size_t i = 0; i < 4; ++i)
    expect_same_point(points[i], time_signals.dwells[i].point);
  for (std::size_t i = 0; i < 3; ++i)
    expect_same_point(points[4 + i], frf_only.dwells[i].point);
  EXPECT_EQ(store.runs_of_sample(sample.id).at(1).source, hem::db::RunSource::rig);
  EXPECT_TRUE(store.frf_points_of_sample(store.create_sample(awkward_sample("empty")).id).empty());
}

TEST(Store, AFailedUploadStoresNothing) {
  Store store(hem::test::scratch_dir() / "hem.sqlite");
  const auto sample = store.create_sample(awkward_sample());
  store.add_run(sample.id, awkward_run(2, 8));
  const auto before = all_counts(store);

  auto check_violation = awkward_run(5, 8);
  check_violation.dwells[2].point.frequency_hz = -1;  // the schema's CHECK refuses it
  if (check_violation.dwells[2].signals) check_violation.dwells[2].signals->frequency_hz = -1;
  const auto message =
      hem::test::invalid_input_message([&] { store.add_run(sample.id, check_violation); });
  EXPECT_TRUE(hem::test::contains(message, "dwell 3"));
  EXPECT_TRUE(hem::test::contains(message, "frequency_hz"));
  EXPECT_EQ(all_counts(store), before);

  auto not_a_number = awkward_run(5, 8);  // refused by the code, after two dwells went in
  not_a_number.dwells[2].point.stiffness_n_per_m = {std::numeric_limits<double>::quiet_NaN(), 1};
  EXPECT_TRUE(hem::test::contains(
      hem::test::invalid_input_message([&] { store.add_run(sample.id, not_a_number); }),
      "k_n_per_m is not a finite number"));
  EXPECT_EQ(all_counts(store), before);

  auto uneven_signals = awkward_run(5, 8);
  uneven_signals.dwells[4].signals->force_n.pop_back();
  EXPECT_THROW(store.add_run(sample.id, uneven_signals), hem::InvalidInput);
  EXPECT_EQ(all_counts(store), before);

  auto bad_hash = awkward_run(1, 0);
  bad_hash.file_sha256_hex = "not a hash";
  EXPECT_TRUE(hem::test::contains(
      hem::test::invalid_input_message([&] { store.add_run(sample.id, bad_hash); }),
      "file_sha256"));
  EXPECT_EQ(all_counts(store), before);

  EXPECT_THROW(store.add_run(sample.id + 100, awkward_run(1, 0)), hem::NotFound);
  EXPECT_EQ(all_counts(store), before);
  EXPECT_EQ(store.runs_of_sample(sample.id).size(), 1U);
}

TEST(Store, ResultsRoundTrip) {
  Store store(hem::test::scratch_dir() / "hem.sqlite");
  const auto sample = store.create_sample(awkward_sample());
  const std::string identify_json = R"({"fn_hz": 10.25, "uncertainty": {"fn_hz": 0.01}})";
  const auto identification =
      store.add_identification(sample.id, {"pim+global-fit", identify_json});
  const auto model = store.add_model(
      sample.id, {"identified", R"({"format": "hem-params v1"})", identification.id});
  const auto diagnosis =
      store.add_diagnosis(sample.id, {"decoupler", R"({"gain": 3.5})", model.id});
  const auto unlinked = store.add_model(sample.id, {"by hand", "{}", std::nullopt});

  const auto read_identification = store.identification(identification.id);
  EXPECT_EQ(read_identification.sample_id, sample.id);
  EXPECT_EQ(read_identification.method, "pim+global-fit");
  EXPECT_EQ(read_identification.result_json, identify_json);
  EXPECT_EQ(read_identification.created_at, identification.created_at);
  const auto read_model = store.model(model.id);
  EXPECT_EQ(read_model.label, "identified");
  EXPECT_EQ(read_model.params_json, R"({"format": "hem-params v1"})");
  EXPECT_EQ(read_model.identification_id, identification.id);
  EXPECT_EQ(store.model(unlinked.id).identification_id, std::nullopt);
  const auto read_diagnosis = store.diagnosis(diagnosis.id);
  EXPECT_EQ(read_diagnosis.cause, "decoupler");
  EXPECT_EQ(read_diagnosis.result_json, R"({"gain": 3.5})");
  EXPECT_EQ(read_diagnosis.model_id, model.id);

  EXPECT_EQ(store.identifications_of_sample(sample.id).size(), 1U);
  ASSERT_EQ(store.models_of_sample(sample.id).size(), 2U);
  EXPECT_EQ(store.models_of_sample(sample.id)[1].id, unlinked.id);
  EXPECT_EQ(store.diagnoses_of_sample(sample.id).size(), 1U);
  EXPECT_EQ(store.list_samples().at(0).last_change_at, unlinked.created_at);

  // A model of another sample's identification is the caller's mistake.
  const auto other = store.create_sample(awkward_sample("other"));
  EXPECT_THROW(store.add_model(other.id, {"x", "{}", identification.id}), hem::InvalidInput);
  EXPECT_THROW(store.add_diagnosis(other.id, {"none", "{}", model.id + 100}), hem::NotFound);
  EXPECT_THROW(store.add_identification(sample.id, {"", "{}"}), hem::InvalidInput);
}

TEST(Store, DeleteCascades) {
  Store store(hem::test::scratch_dir() / "hem.sqlite");
  const auto doomed = store.create_sample(awkward_sample("doomed"));
  const auto kept = store.create_sample(awkward_sample("kept"));
  for (const auto& sample : {doomed, kept}) {
    store.add_run(sample.id, awkward_run(3, 8));
    const auto identification = store.add_identification(sample.id, {"pim", "{}"});
    const auto model = store.add_model(sample.id, {"m", "{}", identification.id});
    store.add_diagnosis(sample.id, {"none", "{}", model.id});
  }
  auto expected = all_counts(store);
  for (auto& [table, rows] : expected)
    rows /= 2;
  const auto doomed_run = store.runs_of_sample(doomed.id).at(0).id;
  store.delete_sample(doomed.id);
  EXPECT_EQ(all_counts(store), expected);
  EXPECT_THROW(store.sample(doomed.id), hem::NotFound);
  EXPECT_THROW(store.run(doomed_run), hem::NotFound);
  EXPECT_EQ(store.runs_of_sample(kept.id).size(), 1U);
  EXPECT_THROW(store.delete_sample(doomed.id), hem::NotFound);
}

TEST(Store, SqlLookingTextIsStoredVerbatim) {
  Store store(hem::test::scratch_dir() / "hem.sqlite");
  const std::string name = "Robert'); DROP TABLE samples;--";
  auto new_sample = awkward_sample(name);
  new_sample.notes = "\" OR 1=1; --";
  const auto sample = store.create_sample(new_sample);
  auto run = awkward_run(1, 0, "x'); DELETE FROM runs;--.csv");
  run.metadata = {{"'; DROP TABLE dwells;--", "1'--"}};
  const auto summary = store.add_run(sample.id, run);
  EXPECT_EQ(store.sample(sample.id).name, name);
  EXPECT_EQ(store.sample(sample.id).notes, new_sample.notes);
  EXPECT_EQ(store.run(summary.id).summary.file_name, run.file_name);
  EXPECT_EQ(store.run(summary.id).summary.metadata, run.metadata);
  EXPECT_EQ(store.list_samples().size(), 1U);
  EXPECT_EQ(count(store, "dwells"), 1);
}

TEST(Store, UnknownIdsAreNotFound) {
  Store store(hem::test::scratch_dir() / "hem.sqlite");
  constexpr Id kUnknown = 4242;
  EXPECT_THROW(store.sample(kUnknown), hem::NotFound);
  EXPECT_THROW(store.update_sample(kUnknown, {}), hem::NotFound);
  EXPECT_THROW(store.delete_sample(kUnknown), hem::NotFound);
  EXPECT_THROW(store.runs_of_sample(kUnknown), hem::NotFound);
  EXPECT_THROW(store.run(kUnknown), hem::NotFound);
  EXPECT_THROW(store.frf_points_of_sample(kUnknown), hem::NotFound);
  EXPECT_THROW(store.identification(kUnknown), hem::NotFound);
  EXPECT_THROW(store.identifications_of_sample(kUnknown), hem::NotFound);
  EXPECT_THROW(store.model(kUnknown), hem::NotFound);
  EXPECT_THROW(store.models_of_sample(kUnknown), hem::NotFound);
  EXPECT_THROW(store.diagnosis(kUnknown), hem::NotFound);
  EXPECT_THROW(store.diagnoses_of_sample(kUnknown), hem::NotFound);
  EXPECT_THROW(store.add_identification(kUnknown, {"pim", "{}"}), hem::NotFound);
  EXPECT_TRUE(hem::test::contains(
      [&] {
        try {
          store.run(kUnknown);
        } catch (const hem::NotFound& error) {
          return std::string(error.what());
        }
        return std::string();
      }(),
      "run 4242 not found"));
}

TEST(Store, CloseAndReopenReadsEverythingBack) {
  const auto path = hem::test::scratch_dir() / "hem.sqlite";
  const auto new_sample = awkward_sample();
  const auto new_run = awkward_run(6, 32);
  hem::db::Sample sample;
  hem::db::RunSummary run;
  hem::db::Model model;
  std::vector<hem::db::SampleSummary> list;
  {
    Store store(path);
    sample = store.create_sample(new_sample);
    run = store.add_run(sample.id, new_run);
    model = store.add_model(sample.id, {"m", R"({"kr_n_per_m": 217840})", std::nullopt});
    list = store.list_samples();
  }
  Store store(path);
  const auto read = store.sample(sample.id);
  EXPECT_EQ(read.name, sample.name);
  expect_same_geometry(read.geometry, new_sample.geometry);
  EXPECT_EQ(read.updated_at, sample.updated_at);
  expect_same_run(store.run(run.id, hem::db::SignalsWanted::include), new_run);
  EXPECT_EQ(store.model(model.id).params_json, model.params_json);
  const auto list_again = store.list_samples();
  ASSERT_EQ(list_again.size(), 1U);
  EXPECT_EQ(list_again[0].run_count, list[0].run_count);
  EXPECT_EQ(list_again[0].last_change_at, list[0].last_change_at);
}

TEST(Store, RunSourceNames) {
  EXPECT_EQ(hem::db::to_string(hem::db::RunSource::upload), "upload");
  EXPECT_EQ(hem::db::run_source_from_string("rig"), hem::db::RunSource::rig);
  EXPECT_THROW(hem::db::run_source_from_string("ftp"), hem::InvalidInput);
}

}  // namespace
