#include "hem_db/migrations.hpp"

#include <string>

#include "hem_db/error.hpp"
#include "hem_db/transaction.hpp"

namespace hem::db {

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
