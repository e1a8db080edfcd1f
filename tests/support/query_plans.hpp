#pragma once
// Every statement hem runs, recorded (hem_db/statement_observer.hpp) and asked for its query
// plan: a full scan of a table fails, but where the statement cannot help it and says so. The
// tests of the store (tests/db/test_store_lists.cpp) and of every route
// (tests/server/test_query_plans.cpp) use it.

#include <atomic>
#include <mutex>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include "hem_db/connection.hpp"
#include "hem_db/statement_observer.hpp"

namespace hem::test {

// Records the statements of the connections opened while it lives, from start() on.
class StatementRecorder {
 public:
  StatementRecorder() { db::observe_statements(&StatementRecorder::record, this); }
  ~StatementRecorder() { db::observe_statements(nullptr, nullptr); }
  StatementRecorder(const StatementRecorder&) = delete;
  StatementRecorder& operator=(const StatementRecorder&) = delete;

  void start() { recording_ = true; }
  void stop() { recording_ = false; }
  std::set<std::string> statements() const {
    const std::lock_guard lock(mutex_);
    return statements_;
  }

 private:
  static void record(void* self, const char* sql) {
    auto& recorder = *static_cast<StatementRecorder*>(self);
    if (!recorder.recording_ || sql[0] == '-') return;  // "-- TRIGGER ..." comments
    const std::lock_guard lock(recorder.mutex_);
    recorder.statements_.insert(sql);
  }
  std::atomic<bool> recording_{false};
  mutable std::mutex mutex_;
  std::set<std::string> statements_;
};

struct PlanCheck {
  int checked = 0;                 // reads and writes whose plans were read
  std::vector<std::string> scans;  // "detail: SQL" of each full scan
};

// The plans of the SELECT, UPDATE and DELETE statements, read on `connection` (a file with hem's
// schema). A table may be read whole only: through an index in the order the statement asks,
// or the table in id order with nothing filtering, up to a LIMIT (LIMIT rows read); as the
// count of a whole table (SQLite counts a b-tree from its pages); in a lookup of a virtual
// table's index (the name search); or by the one statement allowed it and why: a name search
// of one or two characters, which the trigram index cannot take (8 ms at 10^5 samples).
inline PlanCheck check_query_plans(db::Connection& connection,
                                   const std::set<std::string>& statements) {
  const std::regex allowed_whole_read(R"(instr\(lower\(s\.name\))");
  const std::regex scan(R"(^SCAN (\w+))");
  PlanCheck out;
  for (const auto& sql : statements) {
    if (!sql.starts_with("SELECT") && !sql.starts_with("UPDATE") && !sql.starts_with("DELETE"))
      continue;
    if (sql.starts_with("SELECT 1") && sql.find(" FROM ") == std::string::npos) continue;
    auto plan = connection.prepare("EXPLAIN QUERY PLAN " + sql);
    ++out.checked;
    while (plan.step()) {
      const std::string detail = plan.column_text(3);
      if (!std::regex_search(detail, scan)) continue;
      const bool has_where = sql.find(" WHERE ") != std::string::npos;
      const bool ordered_walk = sql.find(" LIMIT ") != std::string::npos &&
                                (detail.find(" USING ") != std::string::npos || !has_where);
      const bool whole_count = sql.starts_with("SELECT COUNT(*)") &&
                               detail.find("COVERING INDEX") != std::string::npos && !has_where;
      const bool virtual_lookup = detail.find("VIRTUAL TABLE INDEX") != std::string::npos;
      const bool constant = detail.find("SCAN CONSTANT ROW") != std::string::npos;
      if (!(ordered_walk || whole_count || virtual_lookup || constant ||
            std::regex_search(sql, allowed_whole_read)))
        out.scans.push_back(detail + ": " + sql);
    }
  }
  return out;
}

}  // namespace hem::test
