#include "hem_db/statement_observer.hpp"

#include <sqlite3.h>

#include <atomic>

namespace hem::db {
namespace {

std::atomic<StatementObserver> g_observer{nullptr};
std::atomic<void*> g_context{nullptr};

int on_statement(unsigned, void*, void*, void* sql) {
  const auto observer = g_observer.load();
  if (observer != nullptr) observer(g_context.load(), static_cast<const char*>(sql));
  return 0;
}

}  // namespace

void observe_statements(StatementObserver observer, void* context) {
  g_context.store(context);
  g_observer.store(observer);
}

namespace detail {
void install_statement_observer(void* handle) {
  if (g_observer.load() == nullptr) return;
  sqlite3_trace_v2(static_cast<sqlite3*>(handle), SQLITE_TRACE_STMT, on_statement, nullptr);
}
}  // namespace detail

}  // namespace hem::db
