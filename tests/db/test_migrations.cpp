// Numbered migrations: applied from empty, idempotent on reopen, a newer database refused.

#include "hem_db/migrations.hpp"

#include <gtest/gtest.h>

#include <set>
#include <string>

#include "hem_db/error.hpp"
#include "hem_db/store.hpp"
#include "hem_test.hpp"

namespace {

using hem::db::Connection;

std::set<std::string> table_names(Connection& connection) {
  auto statement = connection.prepare(
      "SELECT name FROM sqlite_schema WHERE type = 'table' AND name NOT LIKE 'sqlite_%'");
  std::set<std::string> names;
  while (statement.step())
    names.insert(statement.column_text(0));
  return names;
}

TEST(Migrations, AreNumberedWithoutGaps) {
  const auto migrations = hem::db::embedded_migrations();
  ASSERT_GE(migrations.size(), 2U);
  for (std::size_t i = 0; i < migrations.size(); ++i) {
    EXPECT_EQ(migrations[i].version, static_cast<int>(i + 1));
    EXPECT_FALSE(migrations[i].name.empty());
    EXPECT_NE(migrations[i].sql.find("CREATE TABLE"), std::string_view::npos);
  }
}

TEST(Migrations, FromEmptyThenReopenIsIdempotent) {
  const auto path = hem::test::scratch_dir() / "hem.sqlite";
  const int latest = hem::db::embedded_migrations().back().version;
  {
    Connection connection(path);
    EXPECT_EQ(hem::db::schema_version(connection), 0);
    EXPECT_EQ(hem::db::migrate(connection), latest);
    EXPECT_EQ(hem::db::schema_version(connection), latest);
    EXPECT_EQ(table_names(connection),
              (std::set<std::string>{
                  "samples", "runs", "run_metadata", "dwells", "dwell_extras", "identifications",
                  "models", "diagnoses", "jobs", "rig_profiles",
                  // the name search's FTS5 table and its shadow tables
                  "samples_name_search", "samples_name_search_config", "samples_name_search_data",
                  "samples_name_search_docsize", "samples_name_search_idx"}));
  }
  for (int reopen = 0; reopen < 2; ++reopen) {
    hem::db::Store store(path);  // migrates at open: nothing left to do
    EXPECT_EQ(hem::db::schema_version(store.connection()), latest);
  }
}

TEST(Migrations, UpgradesAnOlderDatabase) {
  const auto path = hem::test::scratch_dir() / "hem.sqlite";
  const auto all = hem::db::embedded_migrations();
  {
    Connection connection(path);
    EXPECT_EQ(hem::db::migrate(connection, all.first(1)), 1);
    EXPECT_FALSE(table_names(connection).contains("models"));
  }
  Connection connection(path);
  EXPECT_EQ(hem::db::migrate(connection), all.back().version);
  EXPECT_TRUE(table_names(connection).contains("models"));
}

TEST(Migrations, NewerDatabaseIsRefused) {
  const auto path = hem::test::scratch_dir() / "hem.sqlite";
  const int latest = hem::db::embedded_migrations().back().version;
  {
    hem::db::Store store(path);
    store.connection().execute("PRAGMA user_version = " + std::to_string(latest + 1));
  }
  try {
    hem::db::Store store(path);
    FAIL() << "a database newer than the code was opened";
  } catch (const hem::db::DatabaseError& error) {
    EXPECT_TRUE(hem::test::contains(error.what(), "newer"));
  }
  Connection connection(path);  // and left as it was
  EXPECT_EQ(hem::db::schema_version(connection), latest + 1);
}

TEST(Migrations, AFailingMigrationLeavesThePreviousVersion) {
  const auto path = hem::test::scratch_dir() / "hem.sqlite";
  const hem::db::Migration migrations[] = {
      {1, "good", "CREATE TABLE a (x);"},
      {2, "bad", "CREATE TABLE b (x); CREATE TABLE a (y);"},  // a exists: fails half-way
  };
  Connection connection(path);
  EXPECT_THROW(hem::db::migrate(connection, migrations), hem::db::DatabaseError);
  EXPECT_EQ(hem::db::schema_version(connection), 1);
  EXPECT_EQ(table_names(connection), std::set<std::string>{"a"});
}

}  // namespace
