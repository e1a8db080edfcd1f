// The lists a page at a time (Store::list_samples(query) and the pages of a sample's rows):
// every sort and filter against a reference computed here from the whole list, cursor pages
// against offset pages, and every query through an index (EXPLAIN QUERY PLAN).

#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "db_test_data.hpp"
#include "hem_db/store.hpp"
#include "hem_test.hpp"
#include "query_plans.hpp"

using hem::MountKind;
using hem::db::Page;
using hem::db::SampleOrder;
using hem::db::SampleQuery;
using hem::db::SampleSummary;
using hem::db::Store;

namespace {

constexpr MountKind kKinds[] = {MountKind::rubber, MountKind::inertia_track, MountKind::orifice};

// 90 samples: names with three families and mixed case, three kinds, created and changed at
// times that repeat (ties are broken by id), runs on every third.
void fill(Store& store) {
  const char* const families[] = {"Track Mount", "rubber part", "Orifice \"B\""};
  for (int i = 0; i < 90; ++i) {
    hem::db::NewSample sample;
    sample.name = std::string(families[i % 3]) + " " + std::to_string(100 - i % 37);
    sample.kind = kKinds[(i / 3) % 3];
    const auto created = store.create_sample(sample);
    if (i % 3 == 0) store.add_run(created.id, hem::db::test::awkward_run(1, 0));
  }
  // Times that tie, out of id order.
  store.connection().execute(
      "UPDATE samples SET created_at_unix_ms = 1000 * (id % 7), "
      "last_change_at_unix_ms = 1000 * (id % 11) + 500");
}

std::vector<hem::db::Id> ids(const std::vector<SampleSummary>& rows) {
  std::vector<hem::db::Id> out;
  for (const auto& row : rows)
    out.push_back(row.sample.id);
  return out;
}

std::string lower(std::string text) {
  for (char& c : text)
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

// The query's rows from the whole list, sorted here.
std::vector<hem::db::Id> reference(Store& store, const SampleQuery& query) {
  std::vector<SampleSummary> rows = store.list_samples();
  std::erase_if(rows, [&](const SampleSummary& s) {
    const auto created = s.sample.created_at.time_since_epoch().count();
    const auto changed = s.last_change_at.time_since_epoch().count();
    return (!query.name_contains.empty() &&
            lower(s.sample.name).find(lower(query.name_contains)) == std::string::npos) ||
           (query.kind && s.sample.kind != *query.kind) ||
           (query.created_from && created < query.created_from->time_since_epoch().count()) ||
           (query.created_before && created >= query.created_before->time_since_epoch().count()) ||
           (query.changed_from && changed < query.changed_from->time_since_epoch().count()) ||
           (query.changed_before && changed >= query.changed_before->time_since_epoch().count()) ||
           (query.min_runs && s.run_count < *query.min_runs);
  });
  const auto key = [&](const SampleSummary& s) {
    switch (query.order) {
      case SampleOrder::name:
        return std::make_tuple(std::int64_t{0}, s.sample.name, s.sample.id);
      case SampleOrder::created:
        return std::make_tuple(s.sample.created_at.time_since_epoch().count(), std::string(),
                               s.sample.id);
      case SampleOrder::last_change:
        return std::make_tuple(s.last_change_at.time_since_epoch().count(), std::string(),
                               s.sample.id);
      case SampleOrder::id:
        break;
    }
    return std::make_tuple(std::int64_t{0}, std::string(), s.sample.id);
  };
  std::sort(rows.begin(), rows.end(), [&](const SampleSummary& a, const SampleSummary& b) {
    return query.page.descending ? key(b) < key(a) : key(a) < key(b);
  });
  return ids(rows);
}

// Every page of the query by cursor, then by offset; each must give the reference, and every
// page the reference's total.
void expect_pages_match_reference(Store& store, SampleQuery query, std::int64_t limit) {
  const auto expected = reference(store, query);
  query.page.limit = limit;
  std::vector<hem::db::Id> by_cursor, by_offset;
  for (int page = 0; page < 100; ++page) {
    const Page<SampleSummary> rows = store.list_samples(query);
    EXPECT_EQ(rows.total, static_cast<std::int64_t>(expected.size()));
    const auto page_ids = ids(rows.rows);
    by_cursor.insert(by_cursor.end(), page_ids.begin(), page_ids.end());
    if (!rows.next) break;
    EXPECT_EQ(static_cast<std::int64_t>(rows.rows.size()), limit);
    query.page.after = rows.next;
  }
  query.page.after.reset();
  for (query.page.offset = 0; query.page.offset < static_cast<std::int64_t>(expected.size()) + 1;
       query.page.offset += limit) {
    const auto page_ids = ids(store.list_samples(query).rows);
    by_offset.insert(by_offset.end(), page_ids.begin(), page_ids.end());
  }
  EXPECT_EQ(by_cursor, expected);
  EXPECT_EQ(by_offset, expected);
}

hem::db::Timestamp at_ms(std::int64_t ms) {
  return hem::db::Timestamp(std::chrono::milliseconds(ms));
}

}  // namespace

TEST(StoreLists, EverySortBothWaysPagesLikeTheReference) {
  Store store(hem::test::scratch_dir() / "hem.sqlite");
  fill(store);
  for (const auto order :
       {SampleOrder::id, SampleOrder::name, SampleOrder::created, SampleOrder::last_change}) {
    for (const bool descending : {false, true}) {
      SCOPED_TRACE(testing::Message()
                   << "order " << static_cast<int>(order) << " descending " << descending);
      SampleQuery query;
      query.order = order;
      query.page.descending = descending;
      expect_pages_match_reference(store, query, 7);
    }
  }
}

TEST(StoreLists, FiltersAloneAndTogether) {
  Store store(hem::test::scratch_dir() / "hem.sqlite");
  fill(store);
  const auto check = [&](SampleQuery query) {
    const auto matches = reference(store, query).size();  // some, not all
    EXPECT_GT(matches, 0u);
    EXPECT_LT(matches, 60u);
    query.order = SampleOrder::last_change;
    query.page.descending = true;
    expect_pages_match_reference(store, query, 4);
  };
  SampleQuery query;
  query.name_contains = "track MOUNT";  // three characters or more: the trigram index
  check(query);
  query.name_contains = "9";  // fewer: every name read
  check(query);
  query.name_contains = "\"B\" 9";  // the FTS5 query syntax is not the caller's
  check(query);
  query = {};
  query.kind = MountKind::orifice;
  query.min_runs = 1;
  check(query);
  query = {};
  query.created_from = at_ms(2000);
  query.created_before = at_ms(4000);
  check(query);
  query.changed_from = at_ms(3500);
  query.changed_before = at_ms(9000);
  query.name_contains = "part";
  check(query);
}

TEST(StoreLists, ASamplesRowsPageByIdEitherWay) {
  Store store(hem::test::scratch_dir() / "hem.sqlite");
  const auto sample = store.create_sample(hem::db::test::awkward_sample());
  std::vector<hem::db::Id> runs;
  for (int i = 0; i < 5; ++i)
    runs.push_back(store.add_run(sample.id, hem::db::test::awkward_run(1, 0)).id);
  for (const bool descending : {false, true}) {
    hem::db::PageRequest page;
    page.limit = 2;
    page.descending = descending;
    std::vector<hem::db::Id> seen;
    for (;;) {
      const auto rows = store.runs_of_sample(sample.id, page);
      EXPECT_EQ(rows.total, 5);
      for (const auto& run : rows.rows)
        seen.push_back(run.id);
      if (!rows.next) break;
      page.after = rows.next;
    }
    auto expected = runs;
    if (descending) std::reverse(expected.begin(), expected.end());
    EXPECT_EQ(seen, expected);
  }
  hem::db::PageRequest newest;
  newest.limit = 1;
  newest.descending = true;
  store.add_diagnosis(sample.id, {"none", R"({"n":1})", std::nullopt});
  const auto last = store.add_diagnosis(sample.id, {"none", R"({"n":2})", std::nullopt});
  const auto page = store.diagnoses_of_sample(sample.id, newest);
  ASSERT_EQ(page.rows.size(), 1u);
  EXPECT_EQ(page.rows[0].id, last.id);
  EXPECT_EQ(page.total, 2);
  EXPECT_THROW(store.runs_of_sample(sample.id + 1, newest), hem::NotFound);
}

// Every query of the Store's list and read methods, with every sort and filter, through an
// index (tests/support/query_plans.hpp says what a statement may read whole, and why); the
// server's test_query_plans.cpp does the same for every route.
TEST(StoreLists, EveryQueryOfTheStoreUsesAnIndex) {
  hem::test::StatementRecorder recorder;
  Store store(hem::test::scratch_dir() / "hem.sqlite");
  fill(store);
  recorder.start();

  const auto sample = store.create_sample(hem::db::test::awkward_sample());
  const auto run = store.add_run(sample.id, hem::db::test::awkward_run(3, 16));
  const auto identification = store.add_identification(sample.id, {"pim", "{}"});
  const auto model = store.add_model(sample.id, {"identified", "{}", identification.id});
  const auto diagnosis = store.add_diagnosis(sample.id, {"none", "{}", model.id});
  for (const auto order :
       {SampleOrder::id, SampleOrder::name, SampleOrder::created, SampleOrder::last_change}) {
    for (const bool descending : {false, true}) {
      SampleQuery query;
      query.order = order;
      query.page.descending = descending;
      const auto first = store.list_samples(query);
      query.page.after = first.next;
      store.list_samples(query);
    }
  }
  SampleQuery filtered;
  filtered.name_contains = "mount";
  store.list_samples(filtered);
  filtered.name_contains = "7";
  store.list_samples(filtered);
  filtered = {};
  filtered.kind = MountKind::rubber;
  filtered.min_runs = 1;
  filtered.order = SampleOrder::last_change;
  store.list_samples(filtered);
  for (const auto range : {&SampleQuery::created_from, &SampleQuery::changed_before}) {
    filtered = {};
    filtered.*range = at_ms(3000);
    store.list_samples(filtered);
  }
  filtered = {};
  filtered.min_runs = 1;
  store.list_samples(filtered);
  store.sample(sample.id);
  const hem::db::PageRequest page;
  store.runs_of_sample(sample.id, page);
  store.run(run.id, hem::db::SignalsWanted::include);
  store.frf_points_of_sample(sample.id);
  store.identifications_of_sample(sample.id, page);
  store.models_of_sample(sample.id, page);
  store.latest_model_of_sample(sample.id);
  store.diagnoses_of_sample(sample.id, page);
  store.identification(identification.id);
  store.model(model.id);
  store.diagnosis(diagnosis.id);
  hem::db::SamplePatch patch;
  patch.notes = "n";
  store.update_sample(sample.id, patch);
  store.delete_sample(sample.id);
  recorder.stop();

  const auto check = hem::test::check_query_plans(store.connection(), recorder.statements());
  EXPECT_GT(check.checked, 25);
  for (const auto& scan : check.scans)
    ADD_FAILURE() << "a full scan: " << scan;
}
