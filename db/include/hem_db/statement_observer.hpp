#pragma once
// For the tests that check every statement hem runs (their query plans): once set, each
// Connection opened afterwards reports the SQL of every statement it runs (sqlite3_trace_v2),
// from whichever thread runs it. Not for production: it costs a call per statement.

namespace hem::db {

// `observer(context, sql)` must be safe to call from several threads at once; nullptr stops
// the reports of connections opened after that.
using StatementObserver = void (*)(void* context, const char* sql);
void observe_statements(StatementObserver observer, void* context);

namespace detail {
// Installs the observer, if one is set, on a new connection's handle (connection.cpp).
void install_statement_observer(void* sqlite3_handle);
}  // namespace detail

}  // namespace hem::db
