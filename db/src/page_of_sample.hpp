#pragma once
// Internal to hem_db: the rows of a page (read_page), and one page of a sample's rows of one
// table (runs, identifications, models, diagnoses, jobs) in id order, through the table's index
// on (sample_id, id).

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

// The rows of a statement that asked for one row more than the page (LIMIT limit + 1): the
// page's rows, and the cursor of its last one when the extra row says that more follow.
// `read` makes a Row of a statement's row, `cursor_of` a PageCursor of a Row.
template <typename Read, typename CursorOf>
auto read_page(Statement& statement, std::int64_t limit, Read&& read, CursorOf&& cursor_of) {
  Page<decltype(read(statement))> out;
  while (statement.step()) {
    if (static_cast<std::int64_t>(out.rows.size()) == limit) {
      out.next = cursor_of(out.rows.back());
      break;
    }
    out.rows.push_back(read(statement));
  }
  return out;
}

template <typename Read>
auto page_of_sample(Connection& connection, std::string_view select, std::string_view table,
                    Id sample_id, const PageRequest& page, Read&& read) {
  auto statement = connection.prepare(std::string(select) + page_of_sample_sql(page));
  bind_page_of_sample(statement, sample_id, page);
  auto out = read_page(statement, page.limit, read, [](const auto& row) {
    return PageCursor{0, {}, row.id};
  });
  out.total = count_of_sample(connection, table, sample_id);
  return out;
}

}  // namespace hem::db::detail
