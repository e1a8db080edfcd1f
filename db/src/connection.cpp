#include "hem_db/connection.hpp"

#include <sqlite3.h>

#include <chrono>
#include <string>
#include <thread>
#include <utility>

#include "hem_db/statement_observer.hpp"
#include "sqlite_error.hpp"

namespace hem::db {

Connection::Connection(const std::filesystem::path& path, const ConnectionOptions& options)
    : path_(path) {
  const int flags = options.read_only ? SQLITE_OPEN_READONLY
                                      : SQLITE_OPEN_READWRITE |
                                            (options.create_if_missing ? SQLITE_OPEN_CREATE : 0);
  const int result = sqlite3_open_v2(path.c_str(), &db_, flags, nullptr);
  if (result != SQLITE_OK) {
    // sqlite3_open_v2 allocates a handle even on failure, to carry the message.
    std::string message = "cannot open database " + path.string();
    message.append(": ");
    message.append(db_ != nullptr ? sqlite3_errmsg(db_) : sqlite3_errstr(result));
    sqlite3_close(db_);
    db_ = nullptr;
    throw DatabaseError(message, result);
  }
  sqlite3_extended_result_codes(db_, 1);
  detail::install_statement_observer(db_);
  try {
    // The busy timeout first: switching to WAL takes a lock another process may hold.
    sqlite3_busy_timeout(db_, static_cast<int>(options.busy_timeout.count()));
    if (!options.read_only) switch_to_wal(options.busy_timeout);
    // WAL is durable against application crashes with NORMAL; only a power loss may lose the
    // last commits, never corrupt the file.
    execute("PRAGMA synchronous = NORMAL");
    execute("PRAGMA foreign_keys = ON");
  } catch (...) {
    sqlite3_close(db_);
    throw;
  }
}

// SQLite answers SQLITE_BUSY at once, without its busy handler, when connections to a new file
// switch it to WAL together (one of four threads in eight, seen in the Concurrency test): so the
// switch is tried again until the busy timeout has passed. Once one has switched, the others'
// PRAGMA finds the file in WAL and succeeds.
void Connection::switch_to_wal(std::chrono::milliseconds busy_timeout) {
  const auto deadline = std::chrono::steady_clock::now() + busy_timeout;
  for (;;) {
    const int result = sqlite3_exec(db_, "PRAGMA journal_mode = WAL", nullptr, nullptr, nullptr);
    if (result == SQLITE_OK) return;
    if ((result & 0xff) != SQLITE_BUSY || std::chrono::steady_clock::now() >= deadline)
      detail::throw_sqlite_error(db_, result, "switching the database to WAL");
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
}

Connection::Connection(Connection&& other) noexcept
    : db_(std::exchange(other.db_, nullptr)), path_(std::move(other.path_)) {}

Connection& Connection::operator=(Connection&& other) noexcept {
  if (this != &other) {
    sqlite3_close(db_);
    db_ = std::exchange(other.db_, nullptr);
    path_ = std::move(other.path_);
  }
  return *this;
}

Connection::~Connection() {
  // _v2: should a Statement outlive its Connection, the close waits for its finalisation
  // instead of failing and leaking the handle.
  sqlite3_close_v2(db_);
}

void Connection::execute(std::string_view sql) {
  const std::string text(sql);  // sqlite3_exec wants a terminated string
  char* error = nullptr;
  const int result = sqlite3_exec(db_, text.c_str(), nullptr, nullptr, &error);
  sqlite3_free(error);  // the same message is still in sqlite3_errmsg
  if (result != SQLITE_OK) detail::throw_sqlite_error(db_, result, "executing SQL");
}

Statement Connection::prepare(std::string_view sql) {
  return Statement(db_, sql);
}

std::int64_t Connection::last_insert_rowid() const {
  return sqlite3_last_insert_rowid(db_);
}

std::int64_t Connection::changes() const {
  return sqlite3_changes64(db_);
}

}  // namespace hem::db
