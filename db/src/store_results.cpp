// What was computed from a sample: identifications, models, diagnoses (caller's JSON text).

#include <string>
#include <utility>

#include "hem/support/error.hpp"
#include "hem_db/store.hpp"
#include "hem_db/transaction.hpp"
#include "page_of_sample.hpp"
#include "store_detail.hpp"

namespace hem::db {
namespace {

// A model names an identification and a diagnosis a model; both must be of the same sample.
void require_same_sample(Connection& connection, std::string_view table, std::string_view what,
                         Id id, Id sample_id) {
  std::string sql = "SELECT sample_id FROM ";
  sql.append(table).append(" WHERE id = ?");
  auto statement = connection.prepare(sql);
  statement.bind_int64(1, id);
  if (!statement.step()) detail::throw_not_found(what, id);
  if (statement.column_int64(0) != sample_id) {
    std::string message(what);
    message.append(" ").append(std::to_string(id)).append(" belongs to another sample");
    throw hem::InvalidInput(message);
  }
}

// Runs an INSERT whose parameters are bound; constraint failures get `context`.
void insert(Statement& statement, std::string_view context) {
  try {
    statement.run();
  } catch (const hem::InvalidInput& error) {
    detail::throw_invalid(context, error.what());
  }
}

Identification read_identification(const Statement& row) {
  Identification identification;
  identification.id = row.column_int64(0);
  identification.sample_id = row.column_int64(1);
  identification.method = row.column_text(2);
  identification.result_json = row.column_text(3);
  identification.created_at = detail::from_unix_ms(row.column_int64(4));
  return identification;
}
constexpr std::string_view kIdentificationSelect =
    "SELECT id, sample_id, method, result_json, created_at_unix_ms FROM identifications ";

Model read_model(const Statement& row) {
  Model model;
  model.id = row.column_int64(0);
  model.sample_id = row.column_int64(1);
  model.identification_id = row.column_optional_int64(2);
  model.label = row.column_text(3);
  model.params_json = row.column_text(4);
  model.created_at = detail::from_unix_ms(row.column_int64(5));
  return model;
}
constexpr std::string_view kModelSelect =
    "SELECT id, sample_id, identification_id, label, params_json, created_at_unix_ms FROM models ";

Diagnosis read_diagnosis(const Statement& row) {
  Diagnosis diagnosis;
  diagnosis.id = row.column_int64(0);
  diagnosis.sample_id = row.column_int64(1);
  diagnosis.model_id = row.column_optional_int64(2);
  diagnosis.cause = row.column_text(3);
  diagnosis.result_json = row.column_text(4);
  diagnosis.created_at = detail::from_unix_ms(row.column_int64(5));
  return diagnosis;
}
constexpr std::string_view kDiagnosisSelect =
    "SELECT id, sample_id, model_id, cause, result_json, created_at_unix_ms FROM diagnoses ";

template <typename Read>
auto select_one(Connection& connection, std::string_view select, std::string_view what, Id id,
                Read&& read) {
  auto statement = connection.prepare(std::string(select) + "WHERE id = ?");
  statement.bind_int64(1, id);
  if (!statement.step()) detail::throw_not_found(what, id);
  return read(statement);
}

template <typename Read>
auto select_of_sample(Connection& connection, std::string_view select, Id sample_id, Read&& read) {
  auto statement = connection.prepare(std::string(select) + "WHERE sample_id = ? ORDER BY id");
  statement.bind_int64(1, sample_id);
  std::vector<decltype(read(statement))> rows;
  while (statement.step())
    rows.push_back(read(statement));
  return rows;
}

}  // namespace

Identification Store::add_identification(Id sample_id, const NewIdentification& new_one) {
  Transaction transaction(connection_);
  require_sample(sample_id);
  Identification identification{0, sample_id, new_one.method, new_one.result_json, detail::now()};
  auto statement = connection_.prepare(
      "INSERT INTO identifications (sample_id, method, result_json, created_at_unix_ms) "
      "VALUES (?, ?, ?, ?)");
  statement.bind_int64(1, sample_id)
      .bind_text(2, identification.method)
      .bind_text(3, identification.result_json)
      .bind_int64(4, detail::to_unix_ms(identification.created_at));
  insert(statement, "identification");
  identification.id = connection_.last_insert_rowid();
  transaction.commit();
  return identification;
}

Page<Identification> Store::identifications_of_sample(Id sample_id, const PageRequest& page) {
  Transaction snapshot(connection_, TransactionMode::deferred);
  require_sample(sample_id);
  return detail::page_of_sample(connection_, kIdentificationSelect, "identifications", sample_id,
                                page, read_identification);
}

std::vector<Identification> Store::identifications_of_sample(Id sample_id) {
  Transaction snapshot(connection_, TransactionMode::deferred);
  require_sample(sample_id);
  return select_of_sample(connection_, kIdentificationSelect, sample_id, read_identification);
}

Identification Store::identification(Id id) {
  return select_one(connection_, kIdentificationSelect, "identification", id, read_identification);
}

Model Store::add_model(Id sample_id, const NewModel& new_one) {
  Transaction transaction(connection_);
  require_sample(sample_id);
  if (new_one.identification_id)
    require_same_sample(connection_, "identifications", "identification",
                        *new_one.identification_id, sample_id);
  Model model{
      0, sample_id, new_one.identification_id, new_one.label, new_one.params_json, detail::now()};
  auto statement = connection_.prepare(
      "INSERT INTO models (sample_id, identification_id, label, params_json, created_at_unix_ms) "
      "VALUES (?, ?, ?, ?, ?)");
  statement.bind_int64(1, sample_id)
      .bind_optional_int64(2, model.identification_id)
      .bind_text(3, model.label)
      .bind_text(4, model.params_json)
      .bind_int64(5, detail::to_unix_ms(model.created_at));
  insert(statement, "model");
  model.id = connection_.last_insert_rowid();
  transaction.commit();
  return model;
}

Page<Model> Store::models_of_sample(Id sample_id, const PageRequest& page) {
  Transaction snapshot(connection_, TransactionMode::deferred);
  require_sample(sample_id);
  return detail::page_of_sample(connection_, kModelSelect, "models", sample_id, page, read_model);
}

std::vector<Model> Store::models_of_sample(Id sample_id) {
  Transaction snapshot(connection_, TransactionMode::deferred);
  require_sample(sample_id);
  return select_of_sample(connection_, kModelSelect, sample_id, read_model);
}

std::optional<Model> Store::latest_model_of_sample(Id sample_id) {
  auto statement = connection_.prepare(std::string(kModelSelect) +
                                       "WHERE sample_id = ? ORDER BY id DESC LIMIT 1");
  statement.bind_int64(1, sample_id);
  if (!statement.step()) return std::nullopt;
  return read_model(statement);
}

Model Store::model(Id id) {
  return select_one(connection_, kModelSelect, "model", id, read_model);
}

Diagnosis Store::add_diagnosis(Id sample_id, const NewDiagnosis& new_one) {
  Transaction transaction(connection_);
  require_sample(sample_id);
  if (new_one.model_id)
    require_same_sample(connection_, "models", "model", *new_one.model_id, sample_id);
  Diagnosis diagnosis{
      0, sample_id, new_one.model_id, new_one.cause, new_one.result_json, detail::now()};
  auto statement = connection_.prepare(
      "INSERT INTO diagnoses (sample_id, model_id, cause, result_json, created_at_unix_ms) "
      "VALUES (?, ?, ?, ?, ?)");
  statement.bind_int64(1, sample_id)
      .bind_optional_int64(2, diagnosis.model_id)
      .bind_text(3, diagnosis.cause)
      .bind_text(4, diagnosis.result_json)
      .bind_int64(5, detail::to_unix_ms(diagnosis.created_at));
  insert(statement, "diagnosis");
  diagnosis.id = connection_.last_insert_rowid();
  transaction.commit();
  return diagnosis;
}

Page<Diagnosis> Store::diagnoses_of_sample(Id sample_id, const PageRequest& page) {
  Transaction snapshot(connection_, TransactionMode::deferred);
  require_sample(sample_id);
  return detail::page_of_sample(connection_, kDiagnosisSelect, "diagnoses", sample_id, page,
                                read_diagnosis);
}

std::vector<Diagnosis> Store::diagnoses_of_sample(Id sample_id) {
  Transaction snapshot(connection_, TransactionMode::deferred);
  require_sample(sample_id);
  return select_of_sample(connection_, kDiagnosisSelect, sample_id, read_diagnosis);
}

Diagnosis Store::diagnosis(Id id) {
  return select_one(connection_, kDiagnosisSelect, "diagnosis", id, read_diagnosis);
}

}  // namespace hem::db
