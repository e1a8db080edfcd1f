#include "hem_db/statement.hpp"

#include <sqlite3.h>

#include <string>
#include <utility>

#include "sqlite_error.hpp"

namespace hem::db {

Statement::Statement(sqlite3* db, std::string_view sql) {
  const char* tail = nullptr;
  const int result =
      sqlite3_prepare_v2(db, sql.data(), static_cast<int>(sql.size()), &statement_, &tail);
  if (result != SQLITE_OK) {
    std::string context = "preparing SQL '";
    context.append(sql);
    context.append("'");
    detail::throw_sqlite_error(db, result, context);
  }
  if (statement_ == nullptr) throw DatabaseError("preparing SQL: no statement in the text", 0);
  const std::string_view rest(tail, static_cast<std::size_t>(sql.data() + sql.size() - tail));
  if (rest.find_first_not_of(" \t\r\n;") != std::string_view::npos) {
    sqlite3_finalize(statement_);
    throw DatabaseError("preparing SQL: more than one statement in one Statement", 0);
  }
}

Statement::Statement(Statement&& other) noexcept
    : statement_(std::exchange(other.statement_, nullptr)) {}

Statement& Statement::operator=(Statement&& other) noexcept {
  if (this != &other) {
    sqlite3_finalize(statement_);
    statement_ = std::exchange(other.statement_, nullptr);
  }
  return *this;
}

Statement::~Statement() {
  sqlite3_finalize(statement_);
}

int Statement::parameter_index(std::string_view name) const {
  const std::string text(name);
  const int index = sqlite3_bind_parameter_index(statement_, text.c_str());
  if (index == 0) {
    std::string message = "SQL statement has no parameter ";
    message.append(name);
    throw DatabaseError(message, SQLITE_RANGE);
  }
  return index;
}

void Statement::check_bind(int result, int index) const {
  if (result != SQLITE_OK)
    detail::throw_sqlite_error(sqlite3_db_handle(statement_), result,
                               "binding parameter " + std::to_string(index));
}

Statement& Statement::bind_int64(int index, std::int64_t value) {
  check_bind(sqlite3_bind_int64(statement_, index, value), index);
  return *this;
}

Statement& Statement::bind_double(int index, double value) {
  check_bind(sqlite3_bind_double(statement_, index, value), index);
  return *this;
}

Statement& Statement::bind_text(int index, std::string_view value) {
  check_bind(sqlite3_bind_text64(statement_, index, value.data(), value.size(), SQLITE_TRANSIENT,
                                 SQLITE_UTF8),
             index);
  return *this;
}

Statement& Statement::bind_blob(int index, std::span<const std::byte> value) {
  // A zero-length blob with a null pointer would bind NULL; an empty blob stays a blob.
  static constexpr std::byte kNothing{};
  const void* data = value.empty() ? &kNothing : value.data();
  check_bind(sqlite3_bind_blob64(statement_, index, data, value.size(), SQLITE_TRANSIENT), index);
  return *this;
}

Statement& Statement::bind_null(int index) {
  check_bind(sqlite3_bind_null(statement_, index), index);
  return *this;
}

Statement& Statement::bind_optional_double(int index, const std::optional<double>& value) {
  return value ? bind_double(index, *value) : bind_null(index);
}

Statement& Statement::bind_optional_int64(int index, const std::optional<std::int64_t>& value) {
  return value ? bind_int64(index, *value) : bind_null(index);
}

Statement& Statement::bind_int64(std::string_view name, std::int64_t value) {
  return bind_int64(parameter_index(name), value);
}
Statement& Statement::bind_double(std::string_view name, double value) {
  return bind_double(parameter_index(name), value);
}
Statement& Statement::bind_text(std::string_view name, std::string_view value) {
  return bind_text(parameter_index(name), value);
}
Statement& Statement::bind_blob(std::string_view name, std::span<const std::byte> value) {
  return bind_blob(parameter_index(name), value);
}
Statement& Statement::bind_null(std::string_view name) {
  return bind_null(parameter_index(name));
}
Statement& Statement::bind_optional_double(std::string_view name,
                                           const std::optional<double>& value) {
  return bind_optional_double(parameter_index(name), value);
}
Statement& Statement::bind_optional_int64(std::string_view name,
                                          const std::optional<std::int64_t>& value) {
  return bind_optional_int64(parameter_index(name), value);
}

bool Statement::step() {
  const int result = sqlite3_step(statement_);
  if (result == SQLITE_ROW) return true;
  if (result == SQLITE_DONE) return false;
  // After a failed step the statement must be reset before it can run again; resetting also
  // keeps the error code, which throw_sqlite_error reads.
  sqlite3_reset(statement_);
  std::string context = "running SQL '";
  context.append(sqlite3_sql(statement_));
  context.append("'");
  detail::throw_sqlite_error(sqlite3_db_handle(statement_), result, context);
}

void Statement::run() {
  while (step()) {
  }
}

void Statement::reset() {
  // The result repeats the last step's error, already reported by step().
  sqlite3_reset(statement_);
  sqlite3_clear_bindings(statement_);
}

int Statement::column_count() const {
  return sqlite3_column_count(statement_);
}

bool Statement::is_null(int column) const {
  return sqlite3_column_type(statement_, column) == SQLITE_NULL;
}

std::int64_t Statement::column_int64(int column) const {
  return sqlite3_column_int64(statement_, column);
}

double Statement::column_double(int column) const {
  return sqlite3_column_double(statement_, column);
}

std::string Statement::column_text(int column) const {
  const auto* text = reinterpret_cast<const char*>(sqlite3_column_text(statement_, column));
  // Size after the text call: it is the size of the text form.
  const auto size = static_cast<std::size_t>(sqlite3_column_bytes(statement_, column));
  return text == nullptr ? std::string() : std::string(text, size);
}

std::span<const std::byte> Statement::column_blob_view(int column) const {
  const auto* data = static_cast<const std::byte*>(sqlite3_column_blob(statement_, column));
  const auto size = static_cast<std::size_t>(sqlite3_column_bytes(statement_, column));
  if (data == nullptr) return {};
  return {data, size};
}

std::vector<std::byte> Statement::column_blob(int column) const {
  const auto view = column_blob_view(column);
  return {view.begin(), view.end()};
}

std::optional<double> Statement::column_optional_double(int column) const {
  if (is_null(column)) return std::nullopt;
  return column_double(column);
}

std::optional<std::int64_t> Statement::column_optional_int64(int column) const {
  if (is_null(column)) return std::nullopt;
  return column_int64(column);
}

}  // namespace hem::db
