#pragma once
// hem's mark on its own database files: SQLite's PRAGMA application_id, set when hem creates
// the file. A file that carries another program's mark, or tables that are not hem's, is
// refused before anything is written to it: `hem serve --db` given another program's SQLite
// file used to migrate it and seed demo samples into it.

#include <cstdint>
#include <filesystem>
#include <span>

#include "hem_db/connection.hpp"
#include "hem_db/migrations.hpp"

namespace hem::db {

// "HEM1" in ASCII, as `file` and sqlite3's .dbinfo show it.
inline constexpr std::int32_t kHemApplicationId = 0x48454D31;

// Accepts the connection's database if it is hem's: marked with kHemApplicationId, or empty
// (then marks it), or unmarked with a schema version >= 1 and no tables but those `migrations`
// create (a file of a hem from before the mark: then marks it). Throws DatabaseError naming
// the file and what is wrong with it otherwise, having written nothing.
void claim_hem_database(Connection& connection,
                        std::span<const Migration> migrations = embedded_migrations());

// Opens `path` for a Store. A file that exists is looked at first on a read-only connection and
// refused as claim_hem_database would, so that nothing at all (not even the switch to WAL) is
// written to another program's file.
Connection open_hem_database(const std::filesystem::path& path, const ConnectionOptions& options);

}  // namespace hem::db
