#pragma once
// A transaction as a scope: begun in the constructor, rolled back in the destructor unless
// commit() was called. So an exception anywhere between the two leaves the database as it was.

#include "hem_db/connection.hpp"

namespace hem::db {

enum class TransactionMode {
  // Takes the write lock at BEGIN, waiting up to the busy timeout: use for every transaction
  // that writes. (A deferred transaction that reads first and writes later can fail with
  // SQLITE_BUSY at once in WAL mode, without waiting, when another connection wrote between.)
  immediate,
  // Takes locks as statements need them: for read-only transactions (a consistent snapshot).
  deferred,
};

class Transaction {
 public:
  explicit Transaction(Connection& connection, TransactionMode mode = TransactionMode::immediate);
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  ~Transaction();

  // Throws DatabaseError if the commit fails (the transaction is then rolled back).
  void commit();

 private:
  Connection& connection_;
  bool open_ = true;
};

}  // namespace hem::db
