// hem's mark on its database files (PRAGMA application_id): a file hem creates carries it, a
// file of hem's from before the mark gets it, and another program's SQLite file is refused
// with a clear error and left exactly as it was (never migrated), on real files.

#include "hem_db/database_identity.hpp"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <string>

#include "db_test_data.hpp"
#include "hem_db/error.hpp"
#include "hem_db/store.hpp"
#include "hem_test.hpp"

namespace hem::db {
namespace {

std::int64_t pragma_of(Connection& connection, const std::string& name) {
  auto statement = connection.prepare("PRAGMA " + name);
  statement.step();
  return statement.column_int64(0);
}

std::string refusal(const std::filesystem::path& path) {
  try {
    Store store(path);
  } catch (const DatabaseError& e) {
    return e.what();
  }
  return "";
}

TEST(ApplicationId, HemMarksTheFilesItCreates) {
  const auto path = hem::test::scratch_dir() / "new.sqlite";
  {
    Store store(path);
    (void)store.create_sample(test::awkward_sample());
    EXPECT_EQ(pragma_of(store.connection(), "application_id"), kHemApplicationId);
  }
  Store reopened(path);  // its own mark: accepted
  EXPECT_EQ(reopened.list_samples().size(), 1u);
}

TEST(ApplicationId, AFileOfAnEarlierHemIsAcceptedAndMarked) {
  const auto path = hem::test::scratch_dir() / "old.sqlite";
  {
    Store store(path);
    (void)store.create_sample(test::awkward_sample());
    store.connection().execute("PRAGMA application_id = 0");  // as hem wrote it before the mark
  }
  Store store(path);
  EXPECT_EQ(pragma_of(store.connection(), "application_id"), kHemApplicationId);
  EXPECT_EQ(store.list_samples().size(), 1u);
}

TEST(ApplicationId, AnotherProgramsFileIsRefusedAndLeftAsItWas) {
  const auto path = hem::test::scratch_dir() / "other.sqlite";
  // Written as another program would: SQLite's defaults (a rollback journal, not WAL).
  sqlite3* other = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &other), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(other,
                         "CREATE TABLE users (id INTEGER PRIMARY KEY, name TEXT);"
                         "INSERT INTO users (name) VALUES ('ada')",
                         nullptr, nullptr, nullptr),
            SQLITE_OK);
  sqlite3_close(other);
  const std::string bytes = hem::test::read_file(path);
  const std::string message = refusal(path);
  EXPECT_EQ(hem::test::read_file(path), bytes);  // not a byte written, not even the switch to WAL
  EXPECT_TRUE(hem::test::contains(message, path.string() + " is not hem's")) << message;
  EXPECT_TRUE(hem::test::contains(message, "'users'")) << message;
  Connection after(path);
  EXPECT_EQ(pragma_of(after, "user_version"), 0);  // not migrated
  EXPECT_EQ(pragma_of(after, "application_id"), 0);
  auto tables = after.prepare("SELECT group_concat(name) FROM sqlite_schema WHERE type='table'");
  tables.step();
  EXPECT_EQ(tables.column_text(0), "users");
}

TEST(ApplicationId, AnotherMarkOrForeignTablesBesideHemsAreRefused) {
  // Another program's mark, even on an empty file.
  const auto marked = hem::test::scratch_dir() / "marked.sqlite";
  {
    Connection other(marked);
    other.execute("PRAGMA application_id = 42");
  }
  EXPECT_TRUE(
      hem::test::contains(refusal(marked), "another program's (application_id 0x0000002A)"));
  // hem's tables and one of another program's, unmarked: not hem's file.
  const auto mixed = hem::test::scratch_dir() / "mixed.sqlite";
  {
    Store store(mixed);
    store.connection().execute("PRAGMA application_id = 0");
    store.connection().execute("CREATE TABLE invoices (id INTEGER)");
  }
  EXPECT_TRUE(hem::test::contains(refusal(mixed), "a table 'invoices'"));
  // An empty file (0 bytes) is a new database.
  const auto empty = hem::test::scratch_dir() / "empty.sqlite";
  hem::test::write_file(empty, "");
  Store store(empty);
  EXPECT_EQ(pragma_of(store.connection(), "application_id"), kHemApplicationId);
}

}  // namespace
}  // namespace hem::db
