#pragma once
// Numbered schema migrations (db/migrations/NNN_name.sql, compiled into the library). The
// database's PRAGMA user_version is the number of the last migration applied to it.

#include <span>
#include <string_view>

#include "hem_db/connection.hpp"

namespace hem::db {

struct Migration {
  int version;            // NNN of the file: 1, 2, 3, ... without gaps
  std::string_view name;  // the file name's rest, e.g. "measurements"
  std::string_view sql;   // the file's text
};

// The migrations of db/migrations, in order.
std::span<const Migration> embedded_migrations();

// PRAGMA user_version of the connection's database.
int schema_version(Connection& connection);

// Applies, in order, each migration numbered above the database's version, each in its own
// transaction that also sets user_version (so a failed migration leaves the previous version).
// Returns the version reached. Throws DatabaseError if the database's version is above the last
// of `migrations` (written by a newer hem: refusing is safer than guessing at its schema).
int migrate(Connection& connection, std::span<const Migration> migrations = embedded_migrations());

}  // namespace hem::db
