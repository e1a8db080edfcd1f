// The lists a page at a time (records.hpp, "pages of a list"): the samples by any of their
// sorts and filters, and the SQL that pages a sample's runs and results by id.

#include <string>

#include "hem/io/text.hpp"
#include "hem_db/store.hpp"
#include "hem_db/transaction.hpp"
#include "page_of_sample.hpp"
#include "store_detail.hpp"

namespace hem::db {
namespace detail {

std::string page_of_sample_sql(const PageRequest& page) {
  std::string sql = "WHERE sample_id = :sample";
  if (page.after) sql.append(page.descending ? " AND id < :after_id" : " AND id > :after_id");
  sql.append(page.descending ? " ORDER BY id DESC" : " ORDER BY id");
  sql.append(" LIMIT :limit OFFSET :offset");
  return sql;
}

void bind_page_of_sample(Statement& statement, Id sample_id, const PageRequest& page) {
  statement.bind_int64(":sample", sample_id);
  if (page.after) statement.bind_int64(":after_id", page.after->id);
  statement.bind_int64(":limit", page.limit + 1);
  statement.bind_int64(":offset", page.offset);
}

std::int64_t count_of_sample(Connection& connection, std::string_view table, Id sample_id) {
  auto count =
      connection.prepare("SELECT COUNT(*) FROM " + std::string(table) + " WHERE sample_id = ?");
  count.bind_int64(1, sample_id);
  count.step();
  return count.column_int64(0);
}

}  // namespace detail

namespace {

std::string_view order_column(SampleOrder order) {
  switch (order) {
    case SampleOrder::name:
      return "s.name";
    case SampleOrder::created:
      return "s.created_at_unix_ms";
    case SampleOrder::last_change:
      return "s.last_change_at_unix_ms";
    case SampleOrder::id:
      break;
  }
  return "s.id";
}

// Three characters (not bytes) or more: the trigram index can look the search up.
bool searchable_by_trigrams(std::string_view search) {
  return utf8_length(search) >= 3;
}

// The filters of the query as a WHERE clause over "samples AS s", with named parameters ("" for
// none: a count of the whole table is then a count of its b-tree's pages).
std::string sample_filters(const SampleQuery& query) {
  std::string where;
  if (!query.name_contains.empty()) {
    // Three characters or more: the names the trigram index matches (a phrase of the search's
    // trigrams, case-insensitive); fewer: every name is read (the index cannot take them).
    where.append(searchable_by_trigrams(query.name_contains)
                     ? " AND s.id IN (SELECT rowid FROM samples_name_search "
                       "WHERE samples_name_search MATCH :search)"
                     : " AND instr(lower(s.name), lower(:search)) > 0");
  }
  if (query.kind) where.append(" AND s.kind = :kind");
  if (query.created_from) where.append(" AND s.created_at_unix_ms >= :created_from");
  if (query.created_before) where.append(" AND s.created_at_unix_ms < :created_before");
  if (query.changed_from) where.append(" AND s.last_change_at_unix_ms >= :changed_from");
  if (query.changed_before) where.append(" AND s.last_change_at_unix_ms < :changed_before");
  if (query.min_runs) where.append(" AND s.run_count >= :min_runs");
  if (where.empty()) return where;
  return " WHERE" + where.substr(4);  // the first " AND"
}

void bind_sample_filters(Statement& statement, const SampleQuery& query) {
  if (!query.name_contains.empty()) {
    std::string search = query.name_contains;
    if (searchable_by_trigrams(search)) {  // an FTS5 phrase: in double quotes, each " doubled
      std::string phrase = "\"";
      for (const char c : search)
        phrase.append(c == '"' ? "\"\"" : std::string(1, c));
      search = phrase + "\"";
    }
    statement.bind_text(":search", search);
  }
  if (query.kind) statement.bind_text(":kind", to_string(*query.kind));
  const auto bind_time = [&](const char* name, const std::optional<Timestamp>& time) {
    if (time) statement.bind_int64(name, detail::to_unix_ms(*time));
  };
  bind_time(":created_from", query.created_from);
  bind_time(":created_before", query.created_before);
  bind_time(":changed_from", query.changed_from);
  bind_time(":changed_before", query.changed_before);
  if (query.min_runs) statement.bind_int64(":min_runs", *query.min_runs);
}

// The index that finds the query's rows when neither the name search nor the kind does: a range
// of times, or "with runs". Without it SQLite walks the table in the sort's order and may read
// all of it before it finds a page of recent samples; through it, a query reads the rows that
// match (and sorts them), as its count does.
std::string_view filter_index(const SampleQuery& query) {
  if (!query.name_contains.empty() || query.kind) return "";
  if (query.created_from || query.created_before) return " INDEXED BY samples_by_created";
  if (query.changed_from || query.changed_before) return " INDEXED BY samples_by_last_change";
  if (query.min_runs) return " INDEXED BY samples_by_run_count";
  return "";
}

PageCursor cursor_of(const SampleSummary& row, SampleOrder order) {
  PageCursor cursor;
  cursor.id = row.sample.id;
  if (order == SampleOrder::name) cursor.key_text = row.sample.name;
  if (order == SampleOrder::created) cursor.key_int = detail::to_unix_ms(row.sample.created_at);
  if (order == SampleOrder::last_change) cursor.key_int = detail::to_unix_ms(row.last_change_at);
  return cursor;
}

}  // namespace

Page<SampleSummary> Store::list_samples(const SampleQuery& query) {
  const PageRequest& page = query.page;
  const std::string filters = std::string(filter_index(query)) + sample_filters(query);
  const std::string column(order_column(query.order));
  const bool by_id = query.order == SampleOrder::id;
  const char* const direction = page.descending ? " DESC" : "";

  std::string sql = "SELECT " + detail::sample_columns("s.") +
                    ", s.run_count, s.last_change_at_unix_ms FROM samples AS s" + filters;
  if (page.after) {
    // After the cursor's row in the sort: a keyset, so the index seeks to it.
    const char* const past = page.descending ? " < " : " > ";
    sql.append(filters.empty() ? " WHERE " : " AND ");
    sql.append(by_id ? "s.id" + std::string(past) + ":after_id"
                     : "(" + column + ", s.id)" + past + "(:after_key, :after_id)");
  }
  sql.append(" ORDER BY ").append(column).append(direction);
  if (!by_id) sql.append(", s.id").append(direction);
  sql.append(" LIMIT :limit OFFSET :offset");

  Transaction snapshot(connection_, TransactionMode::deferred);  // the page and its total agree
  auto statement = connection_.prepare(sql);
  bind_sample_filters(statement, query);
  if (page.after) {
    statement.bind_int64(":after_id", page.after->id);
    if (query.order == SampleOrder::name) statement.bind_text(":after_key", page.after->key_text);
    if (!by_id && query.order != SampleOrder::name)
      statement.bind_int64(":after_key", page.after->key_int);
  }
  statement.bind_int64(":limit", page.limit + 1);  // one more: does a next page follow?
  statement.bind_int64(":offset", page.offset);

  Page<SampleSummary> out =
      detail::read_page(statement, page.limit, detail::read_sample_summary,
                        [&](const SampleSummary& row) { return cursor_of(row, query.order); });
  auto count = connection_.prepare("SELECT COUNT(*) FROM samples AS s" + filters);
  bind_sample_filters(count, query);
  count.step();
  out.total = count.column_int64(0);
  return out;
}

}  // namespace hem::db
