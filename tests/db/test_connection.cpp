// Connection, Statement and Transaction: the RAII wrappers over SQLite.

#include "hem_db/connection.hpp"

#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

#include "hem_db/error.hpp"
#include "hem_db/statement.hpp"
#include "hem_db/transaction.hpp"
#include "hem_test.hpp"

namespace {

using hem::db::Connection;
using hem::db::Transaction;

std::string pragma_text(Connection& connection, const std::string& pragma) {
  auto statement = connection.prepare("PRAGMA " + pragma);
  EXPECT_TRUE(statement.step());
  return statement.column_text(0);
}

std::int64_t count_rows(Connection& connection) {
  auto statement = connection.prepare("SELECT COUNT(*) FROM t");
  statement.step();
  return statement.column_int64(0);
}

TEST(Connection, OpensWithWalForeignKeysAndBusyTimeout) {
  Connection connection(
      hem::test::scratch_dir() / "a.sqlite",
      {.busy_timeout = std::chrono::milliseconds(1234), .create_if_missing = true});
  EXPECT_EQ(pragma_text(connection, "journal_mode"), "wal");
  EXPECT_EQ(pragma_text(connection, "foreign_keys"), "1");
  EXPECT_EQ(pragma_text(connection, "busy_timeout"), "1234");
}

TEST(Connection, MissingFileWithoutCreateIsAnError) {
  const auto path = hem::test::scratch_dir() / "missing.sqlite";
  EXPECT_THROW(
      Connection(path, {.busy_timeout = std::chrono::milliseconds(10), .create_if_missing = false}),
      hem::db::DatabaseError);
  EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(Connection, IsMovable) {
  Connection first(hem::test::scratch_dir() / "a.sqlite");
  first.execute("CREATE TABLE t (x)");
  Connection second = std::move(first);
  second.execute("INSERT INTO t VALUES (1)");
  EXPECT_EQ(count_rows(second), 1);
  Connection third(hem::test::test_dir() / "b.sqlite");
  third = std::move(second);
  EXPECT_EQ(count_rows(third), 1);
}

TEST(Statement, BindsAndReadsEveryType) {
  Connection connection(":memory:");
  connection.execute("CREATE TABLE t (i INTEGER, r REAL, s TEXT, b BLOB, n)");
  auto insert = connection.prepare("INSERT INTO t VALUES (:i, :r, :s, :b, :n)");
  const std::string text_with_nul("a\0b'; DROP TABLE t;--", 21);
  const std::vector<std::byte> blob{std::byte{0}, std::byte{0xff}, std::byte{7}};
  insert.bind_int64(":i", -(std::int64_t{1} << 62))
      .bind_double(":r", 1.0 / 3.0)
      .bind_text(":s", text_with_nul)
      .bind_blob(":b", blob)
      .bind_null(":n");
  insert.run();
  insert.reset();
  insert.bind_int64(1, 2).bind_blob(4, std::span<const std::byte>());  // the rest NULL
  insert.run();

  auto select = connection.prepare("SELECT i, r, s, b, n FROM t ORDER BY rowid");
  ASSERT_TRUE(select.step());
  EXPECT_EQ(select.column_count(), 5);
  EXPECT_EQ(select.column_int64(0), -(std::int64_t{1} << 62));
  EXPECT_EQ(select.column_double(1), 1.0 / 3.0);
  EXPECT_EQ(select.column_text(2), text_with_nul);
  EXPECT_EQ(select.column_blob(3), blob);
  EXPECT_TRUE(select.is_null(4));
  EXPECT_EQ(select.column_optional_double(4), std::nullopt);
  ASSERT_TRUE(select.step());
  EXPECT_TRUE(select.is_null(1));
  EXPECT_FALSE(select.is_null(3));  // an empty blob is not NULL
  EXPECT_TRUE(select.column_blob(3).empty());
  EXPECT_FALSE(select.step());
  EXPECT_EQ(count_rows(connection), 2);  // the "DROP TABLE" text was only ever a value
}

TEST(Statement, ErrorsAreExceptions) {
  Connection connection(":memory:");
  connection.execute("CREATE TABLE t (x INTEGER NOT NULL CHECK (x > 0))");
  EXPECT_THROW(connection.prepare("SELEC 1"), hem::db::DatabaseError);
  EXPECT_THROW(connection.prepare("SELECT 1; SELECT 2"), hem::db::DatabaseError);
  auto insert = connection.prepare("INSERT INTO t VALUES (:x)");
  EXPECT_THROW(insert.parameter_index(":y"), hem::db::DatabaseError);
  insert.bind_int64(":x", -1);
  const std::string message = hem::test::invalid_input_message([&] { insert.run(); });
  EXPECT_TRUE(hem::test::contains(message, "CHECK constraint failed"));
  insert.reset();
  insert.bind_int64(":x", 5);
  insert.run();  // usable again after the failure
  EXPECT_EQ(count_rows(connection), 1);
}

TEST(Transaction, RollsBackUnlessCommitted) {
  Connection connection(hem::test::scratch_dir() / "a.sqlite");
  connection.execute("CREATE TABLE t (x)");
  {
    Transaction transaction(connection);
    connection.execute("INSERT INTO t VALUES (1)");
  }
  EXPECT_EQ(count_rows(connection), 0);
  try {
    Transaction transaction(connection);
    connection.execute("INSERT INTO t VALUES (1)");
    throw std::runtime_error("mid-way");
  } catch (const std::runtime_error&) {
  }
  EXPECT_EQ(count_rows(connection), 0);
  {
    Transaction transaction(connection, hem::db::TransactionMode::deferred);
    connection.execute("INSERT INTO t VALUES (1)");
    transaction.commit();
  }
  EXPECT_EQ(count_rows(connection), 1);
}

}  // namespace
