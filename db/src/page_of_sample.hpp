#pragma once
// Internal to hem_db: one page of a sample's rows of one table (runs, identifications, models,
// diagnoses) in id order, through the table's index on (sample_id, id).

#include <string>
#include <string_view>

#include "hem_db/connection.hpp"
#include "hem_db/records.hpp"

namespace hem::db::detail {

// The SQL after `select` ("SELECT ... FROM <table> "): the sample, the cursor, order, limit.
std::string page_of_sample_sql(const PageRequest& page);
// Binds what page_of_sample_sql() names; asks for one row more than the page (is there more?).
void bind_page_of_sample(Statement& statement, Id sample_id, const PageRequest& page);
std::int64_t count_of_sample(Connection& connection, std::string_view table, Id sample_id);

// `read` makes a Row of a statement's row.
template <typename Read>
auto page_of_sample(Connection& connection, std::string_view select, std::string_view table,
                    Id sample_id, const PageRequest& page, Read&& read) {
  auto statement = connection.prepare(std::string(select) + page_of_sample_sql(page));
  bind_page_of_sample(statement, sample_id, page);
  Page<decltype(read(statement))> out;
  while (statement.step()) {
    if (static_cast<std::int64_t>(out.rows.size()) == page.limit) {
      out.next = PageCursor{0, {}, out.rows.back().id};
      break;
    }
    out.rows.push_back(read(statement));
  }
  out.total = count_of_sample(connection, table, sample_id);
  return out;
}

}  // namespace hem::db::detail
