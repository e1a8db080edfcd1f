#include "hem_db/migrations.hpp"

#include <optional>
#include <string>

#include "hem_db/error.hpp"
#include "hem_db/transaction.hpp"
#include "migration_steps.hpp"

namespace hem::db {
namespace {

// A migration that rebuilds a table says so on its first line: SQLite's procedure for that runs
// with foreign keys off (a DROP TABLE would cascade to the tables that reference it), which
// can only be switched outside a transaction, and checks them before the commit.
constexpr std::string_view kForeignKeysOff = "-- hem: foreign_keys off";

// Foreign keys back on when the migration is done, whichever way it ends.
class ForeignKeysOff {
 public:
  explicit ForeignKeysOff(Connection& connection) : connection_(connection) {
    connection_.execute("PRAGMA foreign_keys = OFF");
  }
  ForeignKeysOff(const ForeignKeysOff&) = delete;
  ForeignKeysOff& operator=(const ForeignKeysOff&) = delete;
  ~ForeignKeysOff() {
    try {
      connection_.execute("PRAGMA foreign_keys = ON");
    } catch (...) {  // NOLINT(bugprone-empty-catch): a destructor must not throw
    }
  }

 private:
  Connection& connection_;
};

void require_foreign_keys_kept(Connection& connection) {
  auto check = connection.prepare("PRAGMA foreign_key_check");
  if (check.step()) {
    throw DatabaseError("a row of table " + check.column_text(0) +
                            " lost the row it references in " + check.column_text(2),
                        0);
  }
}

}  // namespace

int schema_version(Connection& connection) {
  auto statement = connection.prepare("PRAGMA user_version");
  statement.step();
  return static_cast<int>(statement.column_int64(0));
}

int migrate(Connection& connection, std::span<const Migration> migrations) {
  const int known = migrations.empty() ? 0 : migrations.back().version;
  const auto refuse_if_newer = [&](int version) {
    if (version <= known) return;
    throw DatabaseError("database " + connection.path().string() + " has schema version " +
                            std::to_string(version) + ", newer than the " + std::to_string(known) +
                            " this hem knows; open it with a newer hem",
                        0);
  };

  int version = schema_version(connection);
  refuse_if_newer(version);
  for (const auto& migration : migrations) {
    if (migration.version <= version) continue;  // an up-to-date file takes no write lock
    std::optional<ForeignKeysOff> foreign_keys_off;
    if (migration.sql.starts_with(kForeignKeysOff)) foreign_keys_off.emplace(connection);
    Transaction transaction(connection);
    // Read again under the write lock: another process opening the same new file may have
    // applied this migration meanwhile.
    version = schema_version(connection);
    refuse_if_newer(version);
    if (migration.version <= version) continue;
    if (migration.version != version + 1)
      throw DatabaseError("migration " + std::to_string(migration.version) + " would follow " +
                              "version " + std::to_string(version) + ": migrations are numbered " +
                              "1, 2, 3, ... without gaps",
                          0);
    try {
      connection.execute(migration.sql);
      run_data_step(connection, migration);
      if (foreign_keys_off) require_foreign_keys_kept(connection);
    } catch (const hem::Error& error) {
      std::string message = "migration ";
      message.append(std::to_string(migration.version)).append("_").append(migration.name);
      message.append(" failed: ").append(error.what());
      throw DatabaseError(message, 0);
    }
    // PRAGMA takes no bound parameters; the value is our own integer.
    connection.execute("PRAGMA user_version = " + std::to_string(migration.version));
    transaction.commit();
    version = migration.version;
  }
  return version;
}

}  // namespace hem::db
