#include "hem_db/transaction.hpp"

namespace hem::db {

Transaction::Transaction(Connection& connection, TransactionMode mode) : connection_(connection) {
  connection_.execute(mode == TransactionMode::immediate ? "BEGIN IMMEDIATE" : "BEGIN DEFERRED");
}

Transaction::~Transaction() {
  if (!open_) return;
  try {
    connection_.execute("ROLLBACK");
  } catch (...) {
    // A failed statement may already have rolled the transaction back (SQLITE_FULL, IOERR);
    // there is nothing left to undo and a destructor must not throw.
  }
}

void Transaction::commit() {
  connection_.execute("COMMIT");
  open_ = false;
}

}  // namespace hem::db
