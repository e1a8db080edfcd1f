#pragma once
// A prepared SQLite statement: bind parameters (by 1-based index or by name, ":name"), step
// through the rows, read columns (0-based), reset to run again. Values only ever enter SQL as
// bound parameters.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

struct sqlite3;
struct sqlite3_stmt;

namespace hem::db {

class Statement {
 public:
  // Prepares the first statement of `sql` (there must be exactly one); throws DatabaseError.
  Statement(sqlite3* db, std::string_view sql);
  Statement(Statement&& other) noexcept;
  Statement& operator=(Statement&& other) noexcept;
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  ~Statement();

  // 1-based index of the named parameter (":name", "@name", "$name"); throws DatabaseError if
  // the statement has none of that name.
  int parameter_index(std::string_view name) const;

  Statement& bind_int64(int index, std::int64_t value);
  Statement& bind_double(int index, double value);
  Statement& bind_text(int index, std::string_view value);  // copied; may contain any bytes
  Statement& bind_blob(int index, std::span<const std::byte> value);  // copied
  Statement& bind_null(int index);
  // NULL when empty.
  Statement& bind_optional_double(int index, const std::optional<double>& value);
  Statement& bind_optional_int64(int index, const std::optional<std::int64_t>& value);

  Statement& bind_int64(std::string_view name, std::int64_t value);
  Statement& bind_double(std::string_view name, double value);
  Statement& bind_text(std::string_view name, std::string_view value);
  Statement& bind_blob(std::string_view name, std::span<const std::byte> value);
  Statement& bind_null(std::string_view name);
  Statement& bind_optional_double(std::string_view name, const std::optional<double>& value);
  Statement& bind_optional_int64(std::string_view name, const std::optional<std::int64_t>& value);

  // Runs to the next row: true if there is one to read, false when the statement is done.
  // A constraint violation throws hem::InvalidInput (the message names the constraint), any
  // other failure DatabaseError.
  bool step();
  // Steps a statement that returns no rows (INSERT, UPDATE, DELETE) to its end.
  void run();
  // Ready to step again from the start, with every parameter unbound (NULL).
  void reset();

  int column_count() const;
  bool is_null(int column) const;
  std::int64_t column_int64(int column) const;
  double column_double(int column) const;
  std::string column_text(int column) const;
  std::vector<std::byte> column_blob(int column) const;
  // The column's bytes, valid until the next step(), reset() or destruction.
  std::span<const std::byte> column_blob_view(int column) const;
  std::optional<double> column_optional_double(int column) const;
  std::optional<std::int64_t> column_optional_int64(int column) const;

  sqlite3_stmt* handle() const noexcept { return statement_; }

 private:
  void check_bind(int result, int index) const;

  sqlite3_stmt* statement_ = nullptr;
};

}  // namespace hem::db
