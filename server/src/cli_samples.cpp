// `hem samples [--db PATH] [filters] [--json]`: the sample list of a hem database a page at a
// time, through the same service as GET /api/samples (the same options under the same names,
// with dashes; --json prints the same JSON), so that a script can read a lab's store without a
// server.

#include <algorithm>
#include <array>
#include <filesystem>
#include <ostream>
#include <string>

#include "hem/support/error.hpp"
#include "hem_db/store.hpp"
#include "hem_server/cli.hpp"
#include "hem_server/cli_args.hpp"
#include "hem_server/text_table.hpp"
#include "services/list_service.hpp"

namespace hem::server {
namespace {

constexpr std::array<OptionSpec, 14> kSamplesOptions{{
    {"db", true, "SQLite file of hem serve (default data/hem.sqlite); never created"},
    {"limit", true, "samples a page, 1-1000 (default 100)"},
    {"offset", true, "samples skipped (or --cursor)"},
    {"cursor", true, "the next_cursor of the previous page"},
    {"sort", true, "id (default), name, created or changed; a leading - for descending"},
    {"name-contains", true, "samples whose name contains this text (any case)"},
    {"kind", true, "samples of this kind (rubber, inertia_track, orifice, ...)"},
    {"created-from", true, "created at or after this ISO 8601 date or UTC time"},
    {"created-before", true, "created before this date or time"},
    {"changed-from", true, "last changed at or after this date or time"},
    {"changed-before", true, "last changed before this date or time"},
    {"min-runs", true, "samples with at least this many runs"},
    {"json", false, "print the page as GET /api/samples answers it"},
    {"help", false, "this text"},
}};

constexpr std::string_view kSamplesUsage =
    "usage: hem samples [--db PATH] [--name-contains TEXT] [--kind KIND] [--sort KEY]\n"
    "                   [--limit N] [--offset N | --cursor C] [--json]\n"
    "Lists the samples of a hem database a page at a time: the same filters, sorts and pages as\n"
    "GET /api/samples (docs/api.md), whose query parameters these options are, with dashes.\n";

}  // namespace

int samples_command(std::span<const std::string> args_in, std::ostream& out, std::ostream&) {
  const Arguments args(args_in, kSamplesOptions);
  if (args.has("help")) {
    out << kSamplesUsage << options_help(kSamplesOptions);
    return kExitOk;
  }
  if (!args.positional().empty())
    throw InvalidInput("hem samples takes no file (the database is --db)");
  services::QueryParameters query;
  for (const auto& option : kSamplesOptions) {
    if (!option.takes_value || option.name == "db") continue;
    if (const auto value = args.value(option.name)) {
      std::string name(option.name);
      std::replace(name.begin(), name.end(), '-', '_');
      query.emplace(name, *value);
    }
  }
  const std::string path = args.value("db").value_or("data/hem.sqlite");
  if (!std::filesystem::is_regular_file(path))
    throw InvalidInput("no hem database at " + path + " (--db names the file of hem serve)");
  db::ConnectionOptions options;
  options.create_if_missing = false;
  db::Store store(path, options);
  const nlohmann::json page = services::sample_list_json(store, query);
  if (args.has("json")) {
    out << page.dump(2) << '\n';
    return kExitOk;
  }
  using Align = TextTable::Align;
  TextTable table({Align::right, Align::left, Align::left, Align::right, Align::left});
  table.row({"id", "name", "kind", "runs", "last change"});
  for (const auto& sample : page["samples"]) {
    table.row({std::to_string(sample["id"].get<long long>()), sample["name"].get<std::string>(),
               sample["kind"].get<std::string>(),
               std::to_string(sample["run_count"].get<long long>()),
               sample["last_change_at"].get<std::string>()});
  }
  table.print(out);
  const auto shown = static_cast<long long>(page["samples"].size());
  const long long first = page["offset"].get<long long>() + 1;
  if (query.count("cursor"))  // a cursor's page has no position to say
    out << shown << " shown of " << page["total"].get<long long>() << " samples";
  else
    out << (shown ? std::to_string(first) + "-" + std::to_string(first + shown - 1) : "none")
        << " of " << page["total"].get<long long>() << " samples";
  if (!page["next_cursor"].is_null())
    out << "; next page: --cursor " << page["next_cursor"].get<std::string>();
  out << '\n';
  return kExitOk;
}

}  // namespace hem::server
