#pragma once
// Turns a failed SQLite call into the exception hem's callers expect.

#include <sqlite3.h>

#include <string>
#include <string_view>

#include "hem/support/error.hpp"
#include "hem_db/error.hpp"

namespace hem::db::detail {

// A constraint violation (CHECK, NOT NULL, UNIQUE, FOREIGN KEY) is the input's fault: the schema
// refuses a value, and the caller is told which rule without the SQL (which an API answer must
// not show). Anything else is the database's, with the context in full for the server's log.
[[noreturn]] inline void throw_sqlite_error(sqlite3* db, int result, std::string_view context) {
  const std::string reason = db != nullptr ? sqlite3_errmsg(db) : sqlite3_errstr(result);
  const int code = db != nullptr ? sqlite3_extended_errcode(db) : result;
  if ((result & 0xff) == SQLITE_CONSTRAINT) {
    throw hem::InvalidInput("the database refused a value (" + reason + ")");
  }
  std::string message(context);
  message.append(": ").append(reason);
  throw DatabaseError(message, code);
}

}  // namespace hem::db::detail
