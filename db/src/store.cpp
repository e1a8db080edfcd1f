// The Store's construction and its samples; runs are in store_runs.cpp, computed results in
// store_results.cpp.

#include "hem_db/store.hpp"

#include <cmath>
#include <string>
#include <utility>

#include "hem/support/error.hpp"
#include "hem_db/database_identity.hpp"
#include "hem_db/migrations.hpp"
#include "hem_db/transaction.hpp"
#include "store_detail.hpp"

namespace hem::db {
namespace detail {

void throw_invalid(std::string_view context, std::string_view message) {
  std::string text(context);
  text.append(": ");
  text.append(message);
  throw hem::InvalidInput(text);
}

void throw_not_found(std::string_view what, Id id) {
  std::string text(what);
  text.append(" ").append(std::to_string(id)).append(" not found");
  throw hem::NotFound(text);
}

// id, name, kind, notes, the geometry, effects_json, created, updated: read by read_sample().
std::string sample_columns(std::string_view table_prefix) {
  std::string columns;
  for (std::string_view column : {"id", "name", "kind", "notes"})
    columns.append(table_prefix).append(column).append(", ");
  for (const auto column : kGeometryColumns)
    columns.append(table_prefix).append(column).append(", ");
  for (std::string_view column : {"effects_json", "created_at_unix_ms"})
    columns.append(table_prefix).append(column).append(", ");
  columns.append(table_prefix).append("updated_at_unix_ms");
  return columns;
}
Sample read_sample(const Statement& row) {
  Sample sample;
  int column = 0;
  sample.id = row.column_int64(column++);
  sample.name = row.column_text(column++);
  sample.kind = mount_kind_from_string(row.column_text(column++));
  sample.notes = row.column_text(column++);
  for (const auto key : kGeometryColumns)
    field_by_key(sample.geometry, key) = row.column_optional_double(column++);
  sample.effects_json = row.column_text(column++);
  sample.created_at = detail::from_unix_ms(row.column_int64(column++));
  sample.updated_at = detail::from_unix_ms(row.column_int64(column++));
  return sample;
}

SampleSummary read_sample_summary(const Statement& row) {
  SampleSummary summary;
  summary.sample = read_sample(row);
  summary.run_count = row.column_int64(kSampleColumnCount);
  summary.last_change_at = from_unix_ms(row.column_int64(kSampleColumnCount + 1));
  return summary;
}

}  // namespace detail

namespace {

using detail::kGeometryColumns;
using detail::kSampleColumnCount;
using detail::read_sample;
using detail::sample_columns;

std::string geometry_column_list() {
  std::string list;
  for (const auto column : kGeometryColumns)
    list.append(column).append(", ");
  return list;
}

// NaN would be stored as NULL (SQLite has no NaN) and read back as "not given"; infinities are
// no geometry either. Effects travel as text (records.hpp).
void check_geometry(const PartialMountParams& geometry, std::string_view context) {
  for (const auto key : kGeometryColumns) {
    const auto& value = field_by_key(geometry, key);
    if (value && !std::isfinite(*value)) {
      std::string message(key);
      message.append(" is not a finite number");
      detail::throw_invalid(context, message);
    }
  }
  if (!geometry.effects.empty())
    detail::throw_invalid(context,
                          "geometry.effects is not stored by hem_db; pass the effects object as "
                          "effects_json text");
}

std::string sample_context(std::string_view name) {
  std::string context = "sample '";
  context.append(name).append("'");
  return context;
}

// Writes every field of `sample` (its id and created time aside) with bound parameters 1...
void bind_sample_fields(Statement& statement, const Sample& sample) {
  int index = 1;
  statement.bind_text(index++, sample.name);
  statement.bind_text(index++, to_string(sample.kind));
  statement.bind_text(index++, sample.notes);
  for (const auto key : kGeometryColumns)
    statement.bind_optional_double(index++, field_by_key(sample.geometry, key));
  statement.bind_text(index++, sample.effects_json);
  statement.bind_int64(index++, detail::to_unix_ms(sample.updated_at));
}

}  // namespace

Store::Store(const std::filesystem::path& path, const ConnectionOptions& options)
    : Store(open_hem_database(path, options)) {}

Store::Store(Connection connection) : connection_(std::move(connection)) {
  claim_hem_database(connection_);  // before any write: another program's file stays as it was
  migrate(connection_);
}

void Store::require_sample(Id sample_id) {
  auto statement = connection_.prepare("SELECT 1 FROM samples WHERE id = ?");
  statement.bind_int64(1, sample_id);
  if (!statement.step()) detail::throw_not_found("sample", sample_id);
}

Sample Store::create_sample(const NewSample& new_sample) {
  const std::string context = sample_context(new_sample.name);
  check_geometry(new_sample.geometry, context);
  Sample sample;
  sample.name = new_sample.name;
  sample.kind = new_sample.kind;
  sample.notes = new_sample.notes;
  sample.geometry = new_sample.geometry;
  sample.effects_json = new_sample.effects_json;
  sample.created_at = sample.updated_at = detail::now();

  std::string sql = "INSERT INTO samples (name, kind, notes, ";
  sql.append(geometry_column_list());
  sql.append("effects_json, updated_at_unix_ms, created_at_unix_ms) VALUES (");
  for (int i = 1; i < kSampleColumnCount - 1; ++i)  // every column but the id
    sql.append("?, ");
  sql.append("?)");
  auto statement = connection_.prepare(sql);
  bind_sample_fields(statement, sample);
  statement.bind_int64(kSampleColumnCount - 1, detail::to_unix_ms(sample.created_at));
  try {
    statement.run();
  } catch (const hem::InvalidInput& error) {
    detail::throw_invalid(context, error.what());
  }
  sample.id = connection_.last_insert_rowid();
  return sample;
}

std::vector<SampleSummary> Store::list_samples() {
  // The run count and the last change are kept by triggers (003_lab_scale.sql).
  auto statement = connection_.prepare("SELECT " + sample_columns("s.") +
                                       ", s.run_count, s.last_change_at_unix_ms FROM samples AS s "
                                       "ORDER BY s.id");
  std::vector<SampleSummary> summaries;
  while (statement.step())
    summaries.push_back(detail::read_sample_summary(statement));
  return summaries;
}

Sample Store::sample(Id id) {
  auto statement =
      connection_.prepare("SELECT " + sample_columns("") + " FROM samples WHERE id = ?");
  statement.bind_int64(1, id);
  if (!statement.step()) detail::throw_not_found("sample", id);
  return read_sample(statement);
}

Sample Store::update_sample(Id id, const SamplePatch& patch) {
  Transaction transaction(connection_);
  Sample sample = this->sample(id);
  const std::string context = sample_context(patch.name.value_or(sample.name));
  check_geometry(patch.geometry, context);
  if (patch.name) sample.name = *patch.name;
  if (patch.kind) sample.kind = *patch.kind;
  if (patch.notes) sample.notes = *patch.notes;
  for (const auto& key : patch.geometry_keys_to_clear) {
    try {
      field_by_key(sample.geometry, key).reset();
    } catch (const hem::InvalidInput& error) {
      detail::throw_invalid(context, error.what());
    }
  }
  sample.geometry = sample.geometry.merged_with(patch.geometry);
  if (patch.effects_json) sample.effects_json = *patch.effects_json;
  sample.updated_at = detail::now();

  std::string sql = "UPDATE samples SET name = ?, kind = ?, notes = ?, ";
  for (const auto column : kGeometryColumns)
    sql.append(column).append(" = ?, ");
  sql.append("effects_json = ?, updated_at_unix_ms = ? WHERE id = ?");
  auto statement = connection_.prepare(sql);
  bind_sample_fields(statement, sample);
  statement.bind_int64(kSampleColumnCount - 1, id);
  try {
    statement.run();
  } catch (const hem::InvalidInput& error) {
    detail::throw_invalid(context, error.what());
  }
  transaction.commit();
  return sample;
}

void Store::delete_sample(Id id) {
  // ON DELETE CASCADE (and foreign_keys = ON) take its runs, dwells and results with it.
  auto statement = connection_.prepare("DELETE FROM samples WHERE id = ?");
  statement.bind_int64(1, id);
  statement.run();
  if (connection_.changes() == 0) detail::throw_not_found("sample", id);
}

}  // namespace hem::db
