// `hem import FILE... --profile NAME`: a rig's files (or hem's own formats) read with a rig
// profile, previewed, written as hem's format or stored as one run of a sample; `hem profiles`:
// the profiles there are. Through the same service as POST /api/import/preview,
// POST /api/samples/{id}/runs?profile= and /api/profiles (services/import_service.hpp), so the
// same files and profile give the same points both ways.

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <ostream>
#include <sstream>
#include <string>

#include "hem/io/frf_csv.hpp"
#include "hem/io/text.hpp"
#include "hem/io/timeseries_csv.hpp"
#include "hem/support/error.hpp"
#include "hem/support/finite_output.hpp"
#include "hem/support/units.hpp"
#include "hem_db/store.hpp"
#include "hem_server/cli.hpp"
#include "hem_server/cli_args.hpp"
#include "hem_server/json_text.hpp"
#include "hem_server/rig_profile_json.hpp"
#include "hem_server/text_table.hpp"
#include "services/import_service.hpp"
#include "services/stored_json.hpp"

namespace hem::server {
namespace {

constexpr std::array<OptionSpec, 10> kImportOptions{{
    {"profile", true, "the rig profile's name (hem profiles), or hem; default: detected"},
    {"profile-file", true, "a rig profile's JSON file instead (docs/formats.md)"},
    {"preview", false, "print what the profile reads (the first rows in SI); store nothing"},
    {"json", false, "with --preview: as POST /api/import/preview answers; with --db: the run"},
    {"out", true, "write the data as hem-timeseries v1 or hem-frf v1 to this file (- stdout)"},
    {"db", true, "store the files as one run in this hem database (of hem serve)"},
    {"sample", true, "with --db: the sample's id"},
    {"protocol", true, "with --db: the test plan's name (else the files' protocol metadata)"},
    {"max-bytes", true, "refuse a file larger than this many bytes (default 4 GiB)"},
    {"help", false, "this text"},
}};

constexpr std::string_view kImportUsage =
    "usage: hem import FILE... [--profile NAME | --profile-file P.json]\n"
    "                  (--preview [--json] | --out hem.csv | --db FILE --sample ID [--json])\n"
    "Reads a rig's delimited files (or hem's own formats) with a rig profile: columns named by\n"
    "the rig's software, kN, mm or um, a loss angle or factor, semicolons and decimal commas, a\n"
    "header block of metadata. Several FILEs make one run (one file per dwell). Without --profile\n"
    "the profile is detected where exactly one reads the first file. --preview shows what is\n"
    "read before anything is stored; --out writes it in hem's format; --db --sample stores it\n"
    "as POST /api/samples/{id}/runs?profile= does. Errors name the file, line and column.\n";

constexpr std::array<OptionSpec, 5> kProfilesOptions{{
    {"db", true, "also the profiles stored in this hem database"},
    {"json", false, "the list as GET /api/profiles answers it"},
    {"put", true, "with --db: store this profile JSON file (a new name, or the lab's own)"},
    {"delete", true, "with --db: delete the lab's profile of this name"},
    {"help", false, "this text"},
}};

constexpr std::string_view kProfilesUsage =
    "usage: hem profiles [NAME] [--db FILE] [--json] [--put P.json | --delete NAME]\n"
    "Lists the rig profiles (hem's built-in ones, and with --db the lab's own), or prints one as\n"
    "its JSON form (a start for a lab's own: edit its name and columns, then --put it).\n";

std::optional<db::Store> import_open_store(const std::string& path) {
  if (!std::filesystem::is_regular_file(path))
    throw InvalidInput("no hem database at " + path + " (--db names the file of hem serve)");
  db::ConnectionOptions options;
  options.create_if_missing = false;
  return std::optional<db::Store>(std::in_place, path, options);
}

std::string import_read_file(const std::string& path, std::size_t max_bytes) {
  std::string text;
  if (path == "-") {
    text.assign(std::istreambuf_iterator<char>(std::cin), std::istreambuf_iterator<char>());
  } else {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InvalidInput("cannot open " + path);
    text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  if (text.size() > max_bytes) {
    throw InvalidInput(path + ": " + std::to_string(text.size()) +
                       " bytes, larger than the limit of " + std::to_string(max_bytes));
  }
  return text;
}

std::string import_display_number(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", value);
  return buffer;
}

void import_print_preview(const services::ImportedRun& run, std::ostream& out) {
  out << "profile: " << run.profile.name() << (run.profile.detected ? " (detected)" : "")
      << (run.profile.rig && !run.profile.rig->built_in ? " (the lab's)" : "") << '\n';
  out << "format:  " << run.format << '\n';
  using Align = TextTable::Align;
  TextTable columns({Align::left, Align::left, Align::left});
  columns.row({"reads", "from", "in"});
  for (const auto& c : run.columns) {
    const std::string from =
        c.column != 0 ? "column " + std::to_string(c.column) + " (" + c.source + ")"
                      : "metadata " + hem::quoted(c.source) + ", line " + std::to_string(c.line);
    columns.row({c.key, from, std::string(to_string(c.unit))});
  }
  columns.print(out, "  ");
  const auto names = rig_row_columns(run.kind);
  std::vector<Align> align{Align::left, Align::right};
  align.insert(align.end(), names.size(), Align::right);
  TextTable rows(align);
  std::vector<std::string> head{"file", "line"};
  for (const auto name : names)
    head.emplace_back(name);
  rows.row(head);
  for (const auto& r : run.first_rows) {
    std::vector<std::string> cells{run.files.at(r.file).name, std::to_string(r.row.line)};
    for (const double v : r.row.values)
      cells.push_back(import_display_number(v));
    rows.row(cells);
  }
  out << "first rows, SI:\n";
  rows.print(out, "  ");
  out << run.files.size() << (run.files.size() == 1 ? " file, " : " files, ") << run.row_count
      << " rows, " << run.dwells.size()
      << (run.kind == CsvFormat::timeseries ? " dwells" : " points") << ", " << run.flagged
      << " flagged\n";
}

void import_write_hem_format(const services::ImportedRun& run, std::ostream& out) {
  CsvMetadata metadata = run.metadata;
  metadata.insert(metadata.begin(), {"source", "hem import --profile " + run.profile.name()});
  if (run.kind == CsvFormat::frf) {
    FrfCsvOptions options;
    options.metadata = metadata;
    const auto points = run.points();
    require_finite(points);
    write_frf_csv(out, points, options);
    return;
  }
  std::vector<DwellSignals> dwells;
  for (const auto& dwell : run.dwells)
    dwells.push_back(*dwell.signals);
  TimeseriesCsvOptions options;
  options.metadata = metadata;
  write_timeseries_csv(out, dwells, options);
}

}  // namespace

int import_command(std::span<const std::string> raw, std::ostream& out, std::ostream& err) {
  const Arguments args(raw, kImportOptions);
  if (args.has("help")) {
    out << kImportUsage << options_help(kImportOptions);
    return kExitOk;
  }
  if (args.positional().empty())
    throw InvalidInput("give the FILEs to import (see hem import --help)");
  const int targets = int{args.has("preview")} + int{args.has("out")} + int{args.has("db")};
  if (targets != 1) {
    throw InvalidInput("give one of --preview, --out FILE, or --db FILE --sample ID");
  }
  if (args.has("db") != args.has("sample")) throw InvalidInput("--db and --sample go together");
  if (args.has("profile") && args.has("profile-file")) {
    throw InvalidInput("give --profile or --profile-file, not both");
  }
  services::ImportOptions options;
  if (const auto limit = args.value("max-bytes")) {
    const double bytes = parse_number(*limit, "--max-bytes");
    if (!(bytes >= 1)) throw InvalidInput("--max-bytes must be at least 1");
    options.csv.max_bytes = static_cast<std::size_t>(bytes);
  }
  std::vector<std::string> texts;
  std::vector<services::ImportFile> files;
  for (const auto& path : args.positional())
    texts.push_back(import_read_file(path, options.csv.max_bytes));
  for (std::size_t i = 0; i < texts.size(); ++i) {
    const std::string& path = args.positional()[i];
    files.push_back(
        {path == "-" ? std::string("stdin") : std::filesystem::path(path).filename().string(),
         texts[i]});
  }
  std::optional<db::Store> store;
  if (const auto path = args.value("db")) store = import_open_store(*path);
  db::Store* const store_pointer = store ? &*store : nullptr;

  services::ChosenProfile profile;
  if (const auto file = args.value("profile-file")) {
    const std::string text = import_read_file(*file, std::size_t{1} << 20);
    profile.rig = services::NamedRigProfile{rig_profile_from_json(parse_json(text, *file), *file),
                                            false, std::nullopt};
  } else {
    try {
      profile = services::choose_profile(args.value("profile").value_or(""), files.front().text,
                                         store_pointer);
    } catch (const NotFound& e) {
      throw InvalidInput(std::string("--profile: ") + e.what());
    } catch (const InvalidInput& e) {
      // Detection read the first file.
      throw InvalidInput(args.positional().front() + ": " + e.what());
    }
  }
  services::ImportedRun run;
  try {
    run = services::import_files(files, profile, options);
  } catch (const InvalidInput& e) {
    // With several files the service names the file; with one, the command does.
    if (files.size() > 1) throw;
    throw InvalidInput(args.positional().front() + ": " + e.what());
  }

  if (args.has("preview")) {
    if (args.has("json")) {
      out << dump_json(services::import_preview_json(run), 2) << '\n';
    } else {
      import_print_preview(run, out);
    }
    return kExitOk;
  }
  if (const auto path = args.value("out")) {
    if (*path == "-") {
      import_write_hem_format(run, out);
    } else {
      std::ofstream file(*path, std::ios::binary);
      if (!file) throw InvalidInput("cannot write " + *path);
      import_write_hem_format(run, file);
    }
    err << "hem import: " << run.dwells.size()
        << (run.kind == CsvFormat::timeseries ? " dwells" : " points") << " read with profile "
        << run.profile.name() << ", " << run.flagged << " flagged\n";
    return kExitOk;
  }
  const double sample = parse_number(args.required("sample"), "--sample");
  if (!(sample >= 1) || sample != std::floor(sample)) {
    throw InvalidInput("--sample must be a sample's id (a whole number from 1)");
  }
  const auto sample_id = static_cast<db::Id>(sample);
  (void)store->sample(sample_id);
  const db::RunSummary summary = store->add_run(
      sample_id,
      services::new_run_from(std::move(run), files, args.value("protocol").value_or("")));
  if (args.has("json")) {
    out << dump_json(services::run_summary_json(summary), 2) << '\n';
  } else {
    out << "run " << summary.id << " of sample " << sample_id << ": " << summary.dwell_count
        << " dwells (" << summary.format << ")\n";
  }
  return kExitOk;
}

int profiles_command(std::span<const std::string> raw, std::ostream& out, std::ostream&) {
  const Arguments args(raw, kProfilesOptions);
  if (args.has("help")) {
    out << kProfilesUsage << options_help(kProfilesOptions);
    return kExitOk;
  }
  if (args.positional().size() > 1) throw InvalidInput("give at most one profile NAME");
  if ((args.has("put") || args.has("delete")) && !args.has("db")) {
    throw InvalidInput("--put and --delete need --db (the database the profile is stored in)");
  }
  std::optional<db::Store> store;
  if (const auto path = args.value("db")) store = import_open_store(*path);
  db::Store* const store_pointer = store ? &*store : nullptr;
  if (const auto file = args.value("put")) {
    const nlohmann::json document =
        parse_json(import_read_file(*file, std::size_t{1} << 20), *file);
    if (!document.is_object() || !document.contains("name") || !document["name"].is_string()) {
      throw InvalidInput(*file + ": missing name (a string)");
    }
    const std::string name = document["name"].get<std::string>();
    const RigProfile profile = services::rig_profile_to_store(document, name, *file);
    bool created = false;
    store->put_rig_profile(name, services::stored_rig_profile_text(profile), &created);
    out << (created ? "stored" : "replaced") << " profile " << name << '\n';
    return kExitOk;
  }
  if (const auto name = args.value("delete")) {
    for (const auto& p : services::rig_profiles_of(nullptr)) {
      if (p.profile.name == *name) {
        throw InvalidInput("profile '" + *name + "' is built in and cannot be deleted");
      }
    }
    store->delete_rig_profile(*name);
    out << "deleted profile " << *name << '\n';
    return kExitOk;
  }
  if (!args.positional().empty()) {
    const auto profile = services::find_rig_profile(store_pointer, args.positional().front());
    out << dump_json(args.has("json") ? services::rig_profile_entry_json(profile)
                                      : rig_profile_to_json(profile.profile),
                     2)
        << '\n';
    return kExitOk;
  }
  if (args.has("json")) {
    const services::QueryParameters query{{"limit", "1000"}};
    out << dump_json(services::rig_profile_list_json(store_pointer, query), 2) << '\n';
    return kExitOk;
  }
  using Align = TextTable::Align;
  TextTable table({Align::left, Align::left, Align::left, Align::left, Align::left});
  table.row({"name", "kind", "of", "files", "description"});
  for (const auto& p : services::rig_profiles_of(store_pointer)) {
    table.row({p.profile.name, p.profile.kind == CsvFormat::timeseries ? "timeseries" : "frf",
               p.built_in ? "hem" : "the lab",
               files_are_parts_of_a_run(p.profile) ? "one run" : "a run each",
               excerpt(p.profile.description, 70)});
  }
  table.print(out);
  return kExitOk;
}

}  // namespace hem::server
