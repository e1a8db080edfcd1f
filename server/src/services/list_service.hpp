#pragma once
// The stored lists a page at a time, for GET /api/samples (and a sample's runs, identifications,
// models, diagnoses) and `hem samples` alike: one parser of the query, one JSON of the page.
//
// A list takes `limit` (1-1000, default 100), `offset` or `cursor` (the `next_cursor` of the
// previous page: its cost does not grow with the depth), and `sort`; the samples also filter by
// `name_contains`, `kind`, `created_from`, `created_before`, `changed_from`, `changed_before`
// (ISO 8601 dates or times, UTC) and `min_runs`. Any other parameter, a parameter given twice, or
// a value out of range is the caller's error (InvalidInput, naming it).

#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "hem_db/store.hpp"

namespace hem::server::services {

// A request's query parameters (httplib's Params is this type).
using QueryParameters = std::multimap<std::string, std::string>;

// Throws InvalidInput for a parameter that is not in `known` or is given twice (ApiRoutes asks
// it of every request, with the names the route declares).
void require_known_parameters(const QueryParameters& query, std::span<const std::string> known,
                              std::string_view where);

db::SampleQuery sample_query_from(const QueryParameters& query);
// For the lists in id order: sort is id (oldest first, the default) or -id (newest first).
db::PageRequest id_page_from(const QueryParameters& query);

// {key: rows, total, limit, offset, next_cursor, next}: `next` is `path` with the same query and
// the next page's cursor instead of its offset or cursor (null on the last page).
nlohmann::json page_json(std::string_view key, nlohmann::json rows, std::int64_t total,
                         const std::optional<db::PageCursor>& next, const db::PageRequest& request,
                         const QueryParameters& query, std::string_view path);

template <typename Row, typename ToJson>
nlohmann::json page_json(std::string_view key, const db::Page<Row>& page, ToJson&& to_json,
                         const db::PageRequest& request, const QueryParameters& query,
                         std::string_view path) {
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& row : page.rows)
    rows.push_back(to_json(row));
  return page_json(key, std::move(rows), page.total, page.next, request, query, path);
}

// GET /api/samples and `hem samples --json`. The caller has refused the parameters the list does
// not take: ApiRoutes by the route's declaration (page_query), the CLI by its option table.
nlohmann::json sample_list_json(db::Store& store, const QueryParameters& query,
                                std::string_view path = "/api/samples");

}  // namespace hem::server::services
