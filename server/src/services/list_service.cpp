#include "list_service.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <chrono>

#include "hem/model/presets.hpp"
#include "hem/support/error.hpp"
#include "stored_json.hpp"

namespace hem::server::services {
namespace {

// The sorts of the sample list, by their name in `sort` (a leading - for descending).
struct SortName {
  std::string_view name;
  db::SampleOrder order;
};
constexpr std::array<SortName, 4> kSampleSorts{{{"id", db::SampleOrder::id},
                                                {"name", db::SampleOrder::name},
                                                {"created", db::SampleOrder::created},
                                                {"changed", db::SampleOrder::last_change}}};

std::optional<std::string> one(const QueryParameters& query, std::string_view name) {
  const auto [first, last] = query.equal_range(std::string(name));
  if (first == last) return std::nullopt;
  return first->second;
}

std::int64_t whole_number(std::string_view text, std::string_view name, std::int64_t low,
                          std::int64_t high) {
  std::int64_t value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || error != std::errc() || end != text.data() + text.size() || value < low ||
      value > high) {
    throw InvalidInput("query parameter " + std::string(name) + " must be a whole number from " +
                       std::to_string(low) + " to " + std::to_string(high) + ", got '" +
                       std::string(text.substr(0, 40)) + "'");
  }
  return value;
}

// "2026-12-24", "2026-12-24T13:05", "2026-12-24T13:05:09", with ".123" and a final Z allowed:
// UTC, to the millisecond.
db::Timestamp utc_time(std::string_view text, std::string_view name) {
  const auto refuse = [&] {
    throw InvalidInput("query parameter " + std::string(name) +
                       " must be an ISO 8601 date or UTC time (2026-12-24 or "
                       "2026-12-24T13:05:09Z), got '" +
                       std::string(text.substr(0, 40)) + "'");
  };
  if (!text.empty() && text.back() == 'Z') text.remove_suffix(1);
  const auto digits = [&](std::size_t at, std::size_t count) {
    if (at + count > text.size()) refuse();
    int value = 0;
    for (std::size_t i = at; i < at + count; ++i) {
      if (text[i] < '0' || text[i] > '9') refuse();
      value = value * 10 + (text[i] - '0');
    }
    return value;
  };
  const auto expect = [&](std::size_t at, char c) {
    if (at >= text.size() || text[at] != c) refuse();
  };
  expect(4, '-');
  expect(7, '-');
  const std::chrono::year_month_day date{std::chrono::year(digits(0, 4)),
                                         std::chrono::month(static_cast<unsigned>(digits(5, 2))),
                                         std::chrono::day(static_cast<unsigned>(digits(8, 2)))};
  if (!date.ok()) refuse();
  std::chrono::milliseconds time_of_day{0};
  if (text.size() > 10) {
    expect(10, 'T');
    const int hours = digits(11, 2), minutes = (expect(13, ':'), digits(14, 2));
    int seconds = 0, millis = 0;
    if (text.size() > 16) seconds = (expect(16, ':'), digits(17, 2));
    if (text.size() > 19) millis = (expect(19, '.'), digits(20, 3));
    if (text.size() > 23 || hours > 23 || minutes > 59 || seconds > 59) refuse();
    time_of_day = std::chrono::hours(hours) + std::chrono::minutes(minutes) +
                  std::chrono::seconds(seconds) + std::chrono::milliseconds(millis);
  } else if (text.size() != 10) {
    refuse();
  }
  return std::chrono::sys_days(date) + time_of_day;
}

std::string hex_of(std::string_view text) {
  constexpr char kDigits[] = "0123456789abcdef";
  std::string out;
  for (const char c : text) {
    out.push_back(kDigits[static_cast<unsigned char>(c) >> 4]);
    out.push_back(kDigits[static_cast<unsigned char>(c) & 0xf]);
  }
  return out;
}

std::optional<std::string> text_of_hex(std::string_view hex) {
  if (hex.size() % 2) return std::nullopt;
  std::string out;
  for (std::size_t i = 0; i < hex.size(); i += 2) {
    unsigned value = 0;
    const auto [end, error] = std::from_chars(hex.data() + i, hex.data() + i + 2, value, 16);
    if (error != std::errc() || end != hex.data() + i + 2) return std::nullopt;
    out.push_back(static_cast<char>(value));
  }
  return out;
}

// The sort key a cursor of `sort` carries: the name, a time in Unix ms, or none (the id alone).
enum class CursorKey { none, text, time };
CursorKey cursor_key_of(std::string_view sort) {
  if (sort.starts_with('-')) sort.remove_prefix(1);
  if (sort == "name") return CursorKey::text;
  if (sort == "created" || sort == "changed") return CursorKey::time;
  return CursorKey::none;
}

// A cursor is "<sort>~<key>~<id>": the sort it was made for (a cursor of another sort would
// seek to the wrong row), the sort key of the page's last row (a time in Unix ms, the name in
// hex, nothing for the id), and its id.
std::string cursor_text(std::string_view sort, const db::PageCursor& cursor) {
  const CursorKey key = cursor_key_of(sort);
  std::string text(sort);
  text.push_back('~');
  if (key == CursorKey::text) text.append(hex_of(cursor.key_text));
  if (key == CursorKey::time) text.append(std::to_string(cursor.key_int));
  text.push_back('~');
  text.append(std::to_string(cursor.id));
  return text;
}

db::PageCursor cursor_from(std::string_view text, std::string_view sort) {
  const auto refuse = [&](std::string_view why) {
    throw InvalidInput("query parameter cursor '" + std::string(text.substr(0, 60)) + "' " +
                       std::string(why) + " (use the next_cursor of a page of this list)");
  };
  const auto first = text.find('~');
  const auto second = first == std::string_view::npos ? first : text.find('~', first + 1);
  if (second == std::string_view::npos) refuse("is not a cursor");
  if (text.substr(0, first) != sort) refuse("belongs to another sort than " + std::string(sort));
  const std::string_view key = text.substr(first + 1, second - first - 1);
  db::PageCursor cursor;
  const CursorKey kind = cursor_key_of(sort);
  if (kind == CursorKey::text) {
    const auto name = text_of_hex(key);
    if (!name) refuse("is not a cursor");
    cursor.key_text = *name;
  } else if (kind == CursorKey::time) {
    cursor.key_int = whole_number(key, "cursor", std::numeric_limits<std::int64_t>::min(),
                                  std::numeric_limits<std::int64_t>::max());
  } else if (!key.empty()) {
    refuse("is not a cursor");
  }
  cursor.id =
      whole_number(text.substr(second + 1), "cursor", 1, std::numeric_limits<std::int64_t>::max());
  return cursor;
}

// limit and offset; the cursor is the caller's (its key depends on the sort).
db::PageRequest page_bounds(const QueryParameters& query, bool descending) {
  db::PageRequest page;
  page.descending = descending;
  if (const auto limit = one(query, "limit"))
    page.limit = whole_number(*limit, "limit", 1, db::kMaxPageLimit);
  if (const auto offset = one(query, "offset")) {
    if (one(query, "cursor"))
      throw InvalidInput("query parameters offset and cursor exclude each other: give one");
    page.offset = whole_number(*offset, "offset", 0, std::numeric_limits<std::int64_t>::max());
  }
  return page;
}

std::string percent_encoded(std::string_view text) {
  std::string out;
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (std::isalnum(u) || c == '-' || c == '_' || c == '.' || c == '~') {
      out.push_back(c);
    } else {
      constexpr char kDigits[] = "0123456789ABCDEF";
      out.push_back('%');
      out.push_back(kDigits[u >> 4]);
      out.push_back(kDigits[u & 0xf]);
    }
  }
  return out;
}

// The sort's name as a cursor records it.
std::string sort_of(const QueryParameters& query, std::string_view fallback) {
  return one(query, "sort").value_or(std::string(fallback));
}

}  // namespace

void require_known_parameters(const QueryParameters& query, std::span<const std::string> known,
                              std::string_view where) {
  for (auto it = query.begin(); it != query.end(); it = query.upper_bound(it->first)) {
    if (std::find(known.begin(), known.end(), it->first) == known.end()) {
      std::string list;
      for (const auto& name : known)
        list.append(list.empty() ? "" : ", ").append(name);
      throw InvalidInput("unknown query parameter '" + it->first.substr(0, 40) + "' for " +
                         std::string(where) +
                         (known.empty() ? " (it takes none)" : " (it takes " + list + ")"));
    }
    if (query.count(it->first) > 1)
      throw InvalidInput("query parameter " + it->first + " is given more than once");
  }
}

db::SampleQuery sample_query_from(const QueryParameters& query) {
  db::SampleQuery out;
  std::string sort = sort_of(query, "id");
  const bool descending = sort.starts_with('-');
  const std::string_view sort_name = std::string_view(sort).substr(descending ? 1 : 0);
  const auto known = std::find_if(kSampleSorts.begin(), kSampleSorts.end(),
                                  [&](const SortName& s) { return s.name == sort_name; });
  if (known == kSampleSorts.end()) {
    throw InvalidInput(
        "query parameter sort must be id, name, created or changed, each with a "
        "leading - for descending order; got '" +
        sort.substr(0, 40) + "'");
  }
  out.order = known->order;
  out.page = page_bounds(query, descending);
  if (const auto cursor = one(query, "cursor")) {
    out.page.after = cursor_from(*cursor, sort);
  }
  if (const auto name = one(query, "name_contains")) {
    if (name->size() > 200)
      throw InvalidInput("query parameter name_contains is longer than 200 bytes");
    out.name_contains = *name;
  }
  if (const auto kind = one(query, "kind")) out.kind = mount_kind_from_string(*kind);
  const auto time = [&](std::string_view name, std::optional<db::Timestamp>& into) {
    if (const auto text = one(query, name)) into = utc_time(*text, name);
  };
  time("created_from", out.created_from);
  time("created_before", out.created_before);
  time("changed_from", out.changed_from);
  time("changed_before", out.changed_before);
  if (const auto min_runs = one(query, "min_runs"))
    out.min_runs = whole_number(*min_runs, "min_runs", 0, std::numeric_limits<std::int64_t>::max());
  return out;
}

db::PageRequest id_page_from(const QueryParameters& query) {
  const std::string sort = sort_of(query, "id");
  if (sort != "id" && sort != "-id") {
    throw InvalidInput(
        "query parameter sort must be id (oldest first) or -id (newest first), "
        "got '" +
        sort.substr(0, 40) + "'");
  }
  db::PageRequest page = page_bounds(query, sort == "-id");
  if (const auto cursor = one(query, "cursor")) page.after = cursor_from(*cursor, sort);
  return page;
}

nlohmann::json page_json(std::string_view key, nlohmann::json rows, std::int64_t total,
                         const std::optional<db::PageCursor>& next, const db::PageRequest& request,
                         const QueryParameters& query, std::string_view path) {
  nlohmann::json out = {
      {std::string(key), std::move(rows)}, {"total", total},         {"limit", request.limit},
      {"offset", request.offset},          {"next_cursor", nullptr}, {"next", nullptr}};
  if (!next) return out;
  const std::string sort = sort_of(query, "id");
  const std::string cursor = cursor_text(sort, *next);
  std::string link(path);
  char separator = '?';
  for (const auto& [name, value] : query) {
    if (name == "cursor" || name == "offset") continue;
    link.push_back(separator);
    link.append(percent_encoded(name)).append("=").append(percent_encoded(value));
    separator = '&';
  }
  link.push_back(separator);
  link.append("cursor=").append(percent_encoded(cursor));
  out["next_cursor"] = cursor;
  out["next"] = link;
  return out;
}

nlohmann::json sample_list_json(db::Store& store, const QueryParameters& query,
                                std::string_view path) {
  const db::SampleQuery sample_query = sample_query_from(query);
  return page_json("samples", store.list_samples(sample_query), sample_summary_json,
                   sample_query.page, query, path);
}

}  // namespace hem::server::services
