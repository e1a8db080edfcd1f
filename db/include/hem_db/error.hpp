#pragma once
// The storage layer's own failure: SQLite could not do what was asked for a reason that is not
// the caller's input (a locked or corrupt file, a full disk, a schema newer than this build).
// The caller's mistakes surface as hem::InvalidInput (a constraint the input violates) and
// hem::NotFound (an unknown id), so the server maps them to 4xx and this one to 5xx.

#include <string>

#include "hem/support/error.hpp"

namespace hem::db {

class DatabaseError : public hem::Error {
 public:
  DatabaseError(const std::string& message, int sqlite_code)
      : hem::Error(message), sqlite_code_(sqlite_code) {}
  // The extended SQLite result code (SQLITE_BUSY, SQLITE_IOERR_..., ...); 0 if not from SQLite.
  int sqlite_code() const noexcept { return sqlite_code_; }

 private:
  int sqlite_code_;
};

}  // namespace hem::db
