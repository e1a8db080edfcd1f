// The Store's rig profiles (db/migrations/005_rig_profiles.sql): a lab's own, by name.

#include <optional>
#include <string>

#include "hem/support/error.hpp"
#include "hem_db/store.hpp"
#include "hem_db/transaction.hpp"
#include "store_detail.hpp"

namespace hem::db {
namespace {

constexpr std::string_view kRigProfileColumns =
    "name, profile_json, created_at_unix_ms, updated_at_unix_ms";

RigProfileRecord read_rig_profile(const Statement& row) {
  RigProfileRecord record;
  record.name = row.column_text(0);
  record.profile_json = row.column_text(1);
  record.created_at = detail::from_unix_ms(row.column_int64(2));
  record.updated_at = detail::from_unix_ms(row.column_int64(3));
  return record;
}

std::string rig_profile_context(std::string_view name) {
  std::string context = "rig profile '";
  context.append(name).append("'");
  return context;
}

// Inserts the profile, or replaces the one of that name (whose created time is `created_at`).
RigProfileRecord write_rig_profile(Connection& connection, std::string_view name,
                                   std::string_view profile_json,
                                   std::optional<Timestamp> created_at) {
  RigProfileRecord record;
  record.name = std::string(name);
  record.profile_json = std::string(profile_json);
  record.updated_at = detail::now();
  record.created_at = created_at.value_or(record.updated_at);
  auto statement = connection.prepare(
      "INSERT INTO rig_profiles (name, profile_json, created_at_unix_ms, updated_at_unix_ms) "
      "VALUES (?, ?, ?, ?) ON CONFLICT (name) DO UPDATE SET profile_json = excluded.profile_json, "
      "updated_at_unix_ms = excluded.updated_at_unix_ms");
  statement.bind_text(1, name)
      .bind_text(2, profile_json)
      .bind_int64(3, detail::to_unix_ms(record.created_at))
      .bind_int64(4, detail::to_unix_ms(record.updated_at));
  try {
    statement.run();
  } catch (const hem::InvalidInput& error) {
    detail::throw_invalid(rig_profile_context(name), error.what());
  }
  return record;
}

}  // namespace

std::vector<RigProfileRecord> Store::rig_profiles() {
  // Bounded like every list the server answers (a lab keeps a handful; the rest stay stored and
  // are read by name).
  auto statement = connection_.prepare("SELECT " + std::string(kRigProfileColumns) +
                                       " FROM rig_profiles ORDER BY name LIMIT 1000");
  std::vector<RigProfileRecord> records;
  while (statement.step())
    records.push_back(read_rig_profile(statement));
  return records;
}

std::optional<RigProfileRecord> Store::find_rig_profile(std::string_view name) {
  auto statement = connection_.prepare("SELECT " + std::string(kRigProfileColumns) +
                                       " FROM rig_profiles WHERE name = ?");
  statement.bind_text(1, name);
  if (!statement.step()) return std::nullopt;
  return read_rig_profile(statement);
}

std::optional<RigProfileRecord> Store::create_rig_profile(std::string_view name,
                                                          std::string_view profile_json) {
  Transaction transaction(connection_);
  if (find_rig_profile(name)) return std::nullopt;
  RigProfileRecord record = write_rig_profile(connection_, name, profile_json, std::nullopt);
  transaction.commit();
  return record;
}

RigProfileRecord Store::put_rig_profile(std::string_view name, std::string_view profile_json,
                                        bool* created) {
  Transaction transaction(connection_);
  const auto existing = find_rig_profile(name);
  RigProfileRecord record =
      write_rig_profile(connection_, name, profile_json,
                        existing ? std::optional<Timestamp>(existing->created_at) : std::nullopt);
  transaction.commit();
  if (created != nullptr) *created = !existing;
  return record;
}

void Store::delete_rig_profile(std::string_view name) {
  auto statement = connection_.prepare("DELETE FROM rig_profiles WHERE name = ?");
  statement.bind_text(1, name);
  statement.run();
  if (connection_.changes() == 0) throw hem::NotFound(rig_profile_context(name) + " not found");
}

}  // namespace hem::db
