#pragma once
// An open SQLite database file, configured the way hem uses every connection: write-ahead log
// (readers do not block the writer), foreign keys enforced (cascading deletes), and a busy
// timeout (a writer waits for another instead of failing at once).
//
// A Connection is used by one thread at a time; open one per thread (it is cheap) to share a
// file between threads or processes.

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <string_view>

#include "hem_db/statement.hpp"

struct sqlite3;

namespace hem::db {

struct ConnectionOptions {
  // How long a statement waits for another connection's write lock before failing with
  // SQLITE_BUSY.
  std::chrono::milliseconds busy_timeout{5000};
  // Create the file if it does not exist (otherwise opening a missing file is an error).
  bool create_if_missing = true;
  // Open for reading only, the file's journal mode left as it is (nothing is written: for
  // looking at a file before it is known to be hem's).
  bool read_only = false;
};

class Connection {
 public:
  // Opens `path` (":memory:" for a private in-memory database); throws DatabaseError.
  explicit Connection(const std::filesystem::path& path, const ConnectionOptions& options = {});
  Connection(Connection&& other) noexcept;
  Connection& operator=(Connection&& other) noexcept;
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;
  ~Connection();

  // Runs SQL without parameters, possibly several statements (schema, pragmas). Anything that
  // carries a value goes through prepare() and bound parameters instead.
  void execute(std::string_view sql);
  Statement prepare(std::string_view sql);

  std::int64_t last_insert_rowid() const;
  // Rows changed by the last INSERT, UPDATE or DELETE.
  std::int64_t changes() const;
  const std::filesystem::path& path() const noexcept { return path_; }
  // For what this wrapper does not cover; the Connection keeps ownership.
  sqlite3* handle() const noexcept { return db_; }

 private:
  void switch_to_wal(std::chrono::milliseconds busy_timeout);

  sqlite3* db_ = nullptr;
  std::filesystem::path path_;
};

}  // namespace hem::db
