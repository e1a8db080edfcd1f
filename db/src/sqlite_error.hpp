#pragma once
// Turns a failed SQLite call into the exception hem's callers expect.

#include <sqlite3.h>

#include <string>
#include <string_view>

#include "hem/error.hpp"
#include "hem_db/error.hpp"

namespace hem::db::detail {

// A constraint violation (CHECK, NOT NULL, UNIQUE, FOREIGN KEY) is the input's fault: the schema
// refuses a value. Anything else is the database's.
[[noreturn]] inline void throw_sqlite_error(sqlite3* db, int result, std::string_view context) {
  std::string message(context);
  message.append(": ");
  message.append(db != nullptr ? sqlite3_errmsg(db) : sqlite3_errstr(result));
  const int code = db != nullptr ? sqlite3_extended_errcode(db) : result;
  if ((result & 0xff) == SQLITE_CONSTRAINT) throw hem::InvalidInput(message);
  throw DatabaseError(message, code);
}

}  // namespace hem::db::detail
