#include "hem_db/database_identity.hpp"

#include <cstdio>
#include <set>
#include <string>
#include <vector>

#include "hem_db/error.hpp"

namespace hem::db {
namespace {

// The tables and views of the database, SQLite's own (sqlite_sequence, sqlite_stat1) aside.
std::vector<std::string> user_tables(Connection& connection) {
  auto statement = connection.prepare(
      "SELECT name FROM sqlite_schema WHERE type IN ('table', 'view') "
      "AND name NOT LIKE 'sqlite\\_%' ESCAPE '\\' ORDER BY name");
  std::vector<std::string> names;
  while (statement.step())
    names.push_back(statement.column_text(0));
  return names;
}

std::int64_t pragma_value(Connection& connection, const char* sql) {
  auto statement = connection.prepare(sql);
  statement.step();
  return statement.column_int64(0);
}

// The tables hem's migrations create, found by applying them to a private in-memory database
// (so that a migration added later is known without a list to keep up to date).
std::set<std::string> tables_of(std::span<const Migration> migrations) {
  Connection scratch(":memory:");
  (void)migrate(scratch, migrations);
  const auto names = user_tables(scratch);
  return {names.begin(), names.end()};
}

[[noreturn]] void refuse(const Connection& connection, const std::string& why) {
  throw DatabaseError("the database " + connection.path().string() + " is not hem's: " + why +
                          "; give hem a file of its own (--db)",
                      0);
}

// Throws unless the database is hem's (see claim_hem_database); true when it is marked already.
bool check_hem_database(Connection& connection, std::span<const Migration> migrations) {
  const auto id = static_cast<std::int32_t>(pragma_value(connection, "PRAGMA application_id"));
  if (id == kHemApplicationId) return true;
  if (id != 0) {
    char hex[16];
    std::snprintf(hex, sizeof hex, "0x%08X", static_cast<unsigned>(id));
    refuse(connection,
           std::string("it is marked as another program's (application_id ") + hex + ")");
  }
  const auto tables = user_tables(connection);
  if (tables.empty()) return false;
  const std::int64_t version = pragma_value(connection, "PRAGMA user_version");
  if (version < 1) {
    refuse(connection, "it holds " + std::to_string(tables.size()) + " table(s), such as '" +
                           tables.front() + "', and no schema version of hem's");
  }
  const auto known = tables_of(migrations);
  for (const auto& table : tables) {
    if (!known.contains(table)) refuse(connection, "it holds a table '" + table + "'");
  }
  return false;
}

}  // namespace

void claim_hem_database(Connection& connection, std::span<const Migration> migrations) {
  if (check_hem_database(connection, migrations)) return;
  // PRAGMA takes no bound parameters; the value is our own constant.
  connection.execute("PRAGMA application_id = " + std::to_string(kHemApplicationId));
}

Connection open_hem_database(const std::filesystem::path& path, const ConnectionOptions& options) {
  std::error_code ec;
  if (std::filesystem::file_size(path, ec) > 0 && !ec) {
    ConnectionOptions look = options;
    look.read_only = true;
    Connection first(path, look);
    (void)check_hem_database(first, embedded_migrations());
  }
  return Connection(path, options);
}

}  // namespace hem::db
