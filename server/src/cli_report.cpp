// `hem report --db PATH --sample ID [-o FILE]`: a sample's printable report, the same HTML as
// GET /api/samples/{id}/report.html (one service: services/sample_report.hpp), so that a lab
// can make its reports from the store without a server.

#include <array>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <string>
#include <system_error>
#include <vector>

#include "hem/support/error.hpp"
#include "hem_db/store.hpp"
#include "hem_server/cli.hpp"
#include "hem_server/cli_args.hpp"
#include "services/sample_report.hpp"

namespace hem::server {
namespace {

constexpr std::array<OptionSpec, 4> kReportOptions{{
    {"db", true, "SQLite file of hem serve (default data/hem.sqlite); never created"},
    {"sample", true, "the sample's id (hem samples lists them)"},
    {"output", true, "write the report to this file (also -o FILE); default standard output"},
    {"help", false, "this text"},
}};

constexpr std::string_view kReportUsage =
    "usage: hem report [--db PATH] --sample ID [-o report.html]\n"
    "A sample's report as one printable HTML page (print it to PDF from a browser): the sample,\n"
    "the provenance of its data, its curves with the latest model, the fixed points, the latest\n"
    "identification and diagnosis. The same bytes as GET /api/samples/{id}/report.html.\n";

// -o FILE as --output FILE.
std::vector<std::string> with_long_output_option(std::span<const std::string> args) {
  std::vector<std::string> out(args.begin(), args.end());
  for (auto& arg : out) {
    if (arg == "-o") arg = "--output";
  }
  return out;
}

long long sample_id_of(const std::string& text) {
  std::size_t used = 0;
  long long id = 0;
  try {
    id = std::stoll(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size() || id < 1) {
    throw InvalidInput("--sample must be a sample's id (a whole number from 1), got '" + text +
                       "'");
  }
  return id;
}

// The whole report or nothing: written beside the file, then renamed over it.
void write_file(const std::filesystem::path& path, const std::string& text) {
  const std::filesystem::path partial = path.string() + ".partial";
  {
    std::ofstream out(partial, std::ios::binary | std::ios::trunc);
    out << text;
    out.close();
    if (!out) {
      std::error_code ignored;
      std::filesystem::remove(partial, ignored);
      throw InvalidInput("cannot write " + path.string());
    }
  }
  std::error_code error;
  std::filesystem::rename(partial, path, error);
  if (error) {
    std::filesystem::remove(partial, error);
    throw InvalidInput("cannot write " + path.string());
  }
}

}  // namespace

int report_command(std::span<const std::string> args_in, std::ostream& out, std::ostream&) {
  const std::vector<std::string> expanded = with_long_output_option(args_in);
  const Arguments args(expanded, kReportOptions);
  if (args.has("help")) {
    out << kReportUsage << options_help(kReportOptions);
    return kExitOk;
  }
  if (!args.positional().empty()) {
    throw InvalidInput("hem report takes no file (the database is --db, the sample --sample)");
  }
  const long long id = sample_id_of(args.required("sample"));
  const std::string path = args.value("db").value_or("data/hem.sqlite");
  if (!std::filesystem::is_regular_file(path))
    throw InvalidInput("no hem database at " + path + " (--db names the file of hem serve)");
  db::ConnectionOptions options;
  options.create_if_missing = false;
  db::Store store(path, options);
  const std::string html = services::sample_report_html(store, id);
  if (const auto output = args.value("output")) {
    write_file(*output, html);
  } else {
    out << html;
  }
  return kExitOk;
}

}  // namespace hem::server
