#pragma once
// Internal to hem_db: the steps of a migration that SQL cannot take (decoding a blob, say), run
// by migrate() inside the migration's transaction, after its SQL.

#include "hem_db/connection.hpp"
#include "hem_db/migrations.hpp"

namespace hem::db {

// Runs the data step of `migration`, if it has one (embedded migrations only, by number and
// name; the test migrations of tests/db have none).
void run_data_step(Connection& connection, const Migration& migration);

}  // namespace hem::db
