#include "services/import_service.hpp"

#include <algorithm>
#include <complex>
#include <memory>
#include <sstream>
#include <utility>

#include "hem/io/builtin_rig_profiles.hpp"
#include "hem/io/frf_csv.hpp"
#include "hem/io/rig_profile_detection.hpp"
#include "hem/io/text.hpp"
#include "hem/measurement/signal.hpp"
#include "hem/support/error.hpp"
#include "hem/support/units.hpp"
#include "hem_db/sha256.hpp"
#include "hem_server/json_text.hpp"
#include "hem_server/rig_profile_json.hpp"
#include "hem_server/text_fields.hpp"
#include "services/stored_json.hpp"
#include "services/text_view_stream.hpp"

namespace hem::server::services {
namespace {

using nlohmann::json;

std::string import_unit_name(RigUnit unit) {
  return std::string(to_string(unit));
}

std::string import_kind_name(CsvFormat kind) {
  return kind == CsvFormat::timeseries ? "timeseries" : "frf";
}

// The message of an error in one of several files names the file.
[[noreturn]] void import_rethrow_in(const std::string& file, bool name_it, const InvalidInput& e) {
  if (!name_it) throw;
  throw InvalidInput(file + ": " + e.what());
}

std::string import_header_columns(std::string_view text) {
  TextViewStream in(text);
  CsvReader reader(in);
  std::string columns;
  for (const auto& c : reader.header().columns)
    columns += (columns.empty() ? "" : ",") + c;
  return excerpt(columns, 200);
}

// Whether the text is one of hem's own formats (its header row and first comment line say).
bool is_hem_format(std::string_view text) {
  try {
    TextViewStream in(text);
    CsvReader reader(in);
    return detect_csv_format(reader.header()).has_value();
  } catch (const InvalidInput&) {
    return false;
  }
}

// The first rows of a file in hem's own formats, as a rig file's are kept, with the columns
// they come from (read again from the start: a streamed hem-timeseries file keeps none).
void hem_format_preview(std::string_view text, CsvFormat format, const CsvReaderOptions& csv,
                        std::size_t file, std::size_t wanted, ImportedRun& run) {
  TextViewStream in(text);
  CsvReader reader(in, csv);
  const auto column = [&](std::string_view name, std::string_view key, RigUnit unit) {
    const std::size_t index = reader.require_column(name);
    if (file == 0) run.columns.push_back({std::string(key), std::string(name), index + 1, 0, unit});
    return index;
  };
  const std::size_t amplitude = column("amplitude_mm", "amplitude", RigUnit::mm);
  const std::size_t frequency = column("frequency_hz", "frequency", RigUnit::hz);
  if (format == CsvFormat::timeseries) {
    const std::size_t time = column("time_s", "time", RigUnit::s);
    const std::size_t displacement = column("displacement_mm", "displacement", RigUnit::mm);
    const std::size_t force = column("force_n", "force", RigUnit::n);
    while (run.first_rows.size() < wanted && reader.next_row()) {
      run.first_rows.push_back(
          {file,
           {reader.line(),
            {reader.number(amplitude, kMmToM), reader.number(frequency), reader.number(time),
             reader.number(displacement, kMmToM), reader.number(force)}}});
    }
    return;
  }
  const bool rectangular = reader.find_column("k_n_per_mm") && reader.find_column("k2_n_per_mm");
  const std::size_t first = rectangular ? column("k_n_per_mm", "k", RigUnit::n_per_mm)
                                        : column("modulus_n_per_mm", "modulus", RigUnit::n_per_mm);
  const std::size_t second = rectangular ? column("k2_n_per_mm", "k2", RigUnit::n_per_mm)
                                         : column("loss_angle_deg", "loss", RigUnit::deg);
  while (run.first_rows.size() < wanted && reader.next_row()) {
    const std::complex<double> k = rectangular
                                       ? std::complex<double>(reader.number(first, kNPerMmToNPerM),
                                                              reader.number(second, kNPerMmToNPerM))
                                       : std::polar(reader.number(first, kNPerMmToNPerM),
                                                    units::deg_to_rad(reader.number(second)));
    run.first_rows.push_back(
        {file,
         {reader.line(),
          {reader.number(amplitude, kMmToM), reader.number(frequency), k.real(), k.imag()}}});
  }
}

void import_hem_file(const ImportFile& file, std::size_t index, const ImportOptions& options,
                     ImportedRun& run) {
  MeasuredRunOptions measured_options;
  measured_options.csv = options.csv;
  measured_options.keep_signals = true;
  MeasuredRun measured = read_measured_run(
      [&file] { return std::make_unique<TextViewStream>(file.text); }, measured_options);
  if (index == 0) {
    run.kind = measured.format;
    run.format = measured.format_name();
  } else if (measured.format != run.kind) {
    throw InvalidInput("is " + measured.format_name() + ", the first file " + run.format +
                       ": the files of one run are of one kind");
  }
  ImportedFile summary{file.name, measured.dwells.size(), 0};
  for (const auto& dwell : measured.dwells)
    summary.rows += dwell.signals ? dwell.signals->time_s.size() : 1;
  if (run.first_rows.size() < kPreviewRows) {
    hem_format_preview(file.text, run.kind, options.csv, index, kPreviewRows, run);
  }
  for (auto& [key, value] : measured.header.metadata) {
    if (!find_metadata(run.metadata, key)) run.metadata.emplace_back(key, value);
  }
  run.flagged += measured.flagged;
  for (auto& dwell : measured.dwells)
    run.dwells.push_back(std::move(dwell));
  run.files.push_back(std::move(summary));
}

void import_rig_file(const ImportFile& file, std::size_t index, const RigProfile& profile,
                     const ImportOptions& options, ImportedRun& run) {
  RigReadOptions read_options;
  read_options.csv = options.csv;
  read_options.first_rows = kPreviewRows - std::min(kPreviewRows, run.first_rows.size());
  TextViewStream in(file.text);
  RigFileRead read;
  ImportedFile summary{file.name, 0, 0};
  if (profile.kind == CsvFormat::timeseries) {
    read = stream_rig_timeseries(
        in, profile,
        [&](DwellSignals&& dwell) {
          MeasuredDwell measured{estimate_dwell(dwell).point, std::nullopt};
          if (!measured.point.flags.empty()) ++run.flagged;
          measured.signals = std::move(dwell);
          run.dwells.push_back(std::move(measured));
          ++summary.dwells;
        },
        read_options);
  } else {
    RigFrf frf = read_rig_frf(in, profile, read_options);
    read = std::move(frf.file);
    for (auto& point : frf.points)
      run.dwells.push_back({std::move(point), std::nullopt});
    summary.dwells = frf.points.size();
  }
  summary.rows = read.row_count;
  run.row_count += read.row_count;
  if (index == 0) run.columns = read.columns;
  for (auto& row : read.first_rows)
    run.first_rows.push_back({index, std::move(row)});
  for (auto& [key, value] : read.header.metadata) {
    if (!find_metadata(run.metadata, key)) run.metadata.emplace_back(key, value);
  }
  run.files.push_back(std::move(summary));
}

// "a.csv, b.csv" while it is a file name (255 characters), else "a.csv and 173 more files".
std::string import_run_file_name(std::span<const ImportFile> files) {
  if (files.size() == 1) return files.front().name;
  std::string joined;
  for (const auto& f : files)
    joined += (joined.empty() ? "" : ", ") + f.name;
  if (utf8_length(joined) <= kFileNameLimit.max_length) return joined;
  std::string first = files.front().name;
  const std::string more = " and " + std::to_string(files.size() - 1) + " more files";
  return excerpt(first, kFileNameLimit.max_length - more.size() - 3) + more;
}

json import_found_column_json(const RigColumnFound& found) {
  json out = {{"key", found.key}, {"from", found.source}, {"unit", import_unit_name(found.unit)}};
  if (found.column != 0) {
    out["column"] = found.column;
  } else {
    out["metadata_line"] = found.line;
  }
  return out;
}

}  // namespace

std::string ChosenProfile::name() const {
  return rig ? rig->profile.name : std::string(kHemFormatsName);
}

std::vector<FrfPoint> ImportedRun::points() const {
  std::vector<FrfPoint> out;
  out.reserve(dwells.size());
  for (const auto& dwell : dwells)
    out.push_back(dwell.point);
  return out;
}

std::vector<NamedRigProfile> rig_profiles_of(db::Store* store) {
  std::vector<NamedRigProfile> profiles;
  for (const auto& profile : builtin_rig_profiles())
    profiles.push_back({profile, true, std::nullopt});
  if (store == nullptr) return profiles;
  for (auto& record : store->rig_profiles()) {
    const std::string where = "stored profile " + hem::quoted(record.name);
    RigProfile profile = rig_profile_from_json(parse_json(record.profile_json, where), where);
    profiles.push_back({std::move(profile), false, std::move(record)});
  }
  return profiles;
}

NamedRigProfile find_rig_profile(db::Store* store, std::string_view name) {
  auto profiles = rig_profiles_of(store);
  for (auto& profile : profiles) {
    if (profile.profile.name == name) return std::move(profile);
  }
  std::string names(kHemFormatsName);
  for (const auto& profile : profiles)
    names += ", " + profile.profile.name;
  throw NotFound("no profile " + hem::quoted(name) + " (there are: " + excerpt(names, 400) + ")");
}

ChosenProfile choose_profile(std::string_view requested, std::string_view first_text,
                             db::Store* store) {
  if (requested == kHemFormatsName) return {};
  if (!requested.empty()) return {find_rig_profile(store, requested), false};
  if (is_hem_format(first_text)) return {std::nullopt, true};
  auto profiles = rig_profiles_of(store);
  std::vector<RigProfile> candidates;
  for (const auto& p : profiles)
    candidates.push_back(p.profile);
  const auto trials = try_rig_profiles(first_text, candidates);
  std::vector<std::size_t> matches;
  for (std::size_t i = 0; i < trials.size(); ++i) {
    if (trials[i].reads) matches.push_back(i);
  }
  if (matches.size() == 1) return {std::move(profiles[matches.front()]), true};
  if (matches.empty()) {
    // A profile whose header row is there says what else is not as it reads it.
    for (std::size_t i = 0; i < trials.size(); ++i) {
      if (!trials[i].header_found) continue;
      throw ProfileCannotRead("the file has the header row of profile " +
                                  hem::quoted(profiles[i].profile.name) +
                                  ", which cannot read it: " + trials[i].error,
                              profiles[i].profile.name);
    }
    // Not even a header row: the reader's error (naming the line) goes as it is.
    const std::string header = import_header_columns(first_text);
    throw InvalidInput("neither hem-frf v1 nor hem-timeseries v1 (header: " + header +
                       "), and no rig profile reads it: choose or make one for this file (see "
                       "docs/formats.md)");
  }
  std::string names;
  for (const auto i : matches)
    names += (names.empty() ? "" : ", ") + profiles[i].profile.name;
  throw InvalidInput("several rig profiles read this file (" + names + "): choose one");
}

ImportedRun import_files(std::span<const ImportFile> files, const ChosenProfile& profile,
                         const ImportOptions& options) {
  if (files.empty()) throw InvalidInput("no file to import");
  if (files.size() > kMaxImportFiles) {
    throw InvalidInput(std::to_string(files.size()) + " files; a run takes at most " +
                       std::to_string(kMaxImportFiles));
  }
  ImportedRun run;
  run.profile = profile;
  if (profile.rig) {
    run.kind = profile.rig->profile.kind;
    run.format = "rig profile " + profile.rig->profile.name;
  }
  const bool several = files.size() > 1;
  for (std::size_t i = 0; i < files.size(); ++i) {
    const ImportFile& file = files[i];
    try {
      // What is stored is served as JSON later: nothing but UTF-8 may go in (a latin-1 byte in
      // a comment was stored, and every GET of the sample failed after).
      if (const auto bad = first_invalid_utf8(file.text)) {
        const auto line =
            1 + std::count(file.text.begin(), file.text.begin() + static_cast<std::ptrdiff_t>(*bad),
                           '\n');
        require_utf8(file.text.substr(*bad, 1), "line " + std::to_string(line));
      }
      if (profile.rig) {
        import_rig_file(file, i, profile.rig->profile, options, run);
      } else {
        import_hem_file(file, i, options, run);
      }
    } catch (const InvalidInput& e) {
      import_rethrow_in(file.name, several, e);
    }
  }
  if (!profile.rig) {
    run.row_count = 0;
    for (const auto& f : run.files)
      run.row_count += f.rows;
  }
  if (run.dwells.empty()) {
    throw InvalidInput(several ? "the files have no data rows" : "the file has no data rows");
  }
  return run;
}

db::NewRun new_run_from(ImportedRun&& run, std::span<const ImportFile> files,
                        std::string protocol) {
  db::NewRun out;
  out.protocol = std::move(protocol);
  out.source = db::RunSource::upload;
  out.format = run.format;
  out.file_name = import_run_file_name(files);
  db::Sha256 digest;
  std::int64_t bytes = 0;
  for (const auto& f : files) {
    digest.update(f.text);
    bytes += static_cast<std::int64_t>(f.text.size());
  }
  out.file_sha256_hex = db::to_hex(digest.finish());
  out.file_size_bytes = bytes;
  for (auto& [key, value] : run.metadata)
    out.metadata.emplace(key, value);
  if (out.protocol.empty()) {
    if (const auto p = find_metadata(run.metadata, "protocol")) out.protocol = *p;
  }
  for (auto& dwell : run.dwells)
    out.dwells.push_back({std::move(dwell.point), std::move(dwell.signals)});
  return out;
}

json import_preview_json(const ImportedRun& run) {
  json profile = {{"name", run.profile.name()},
                  {"built_in", run.profile.rig ? run.profile.rig->built_in : true},
                  {"detected", run.profile.detected},
                  {"description", run.profile.rig ? run.profile.rig->profile.description
                                                  : std::string("hem's own formats (hem-timeseries "
                                                                "v1, hem-frf v1)")}};
  json columns = json::array();
  for (const auto& c : run.columns)
    columns.push_back(import_found_column_json(c));
  json row_columns = json::array();
  for (const auto name : rig_row_columns(run.kind))
    row_columns.push_back(std::string(name));
  json rows = json::array();
  for (const auto& r : run.first_rows)
    rows.push_back(
        {{"file", run.files.at(r.file).name}, {"line", r.row.line}, {"values", r.row.values}});
  json points = json::array();
  for (const auto& dwell : run.dwells) {
    const FrfPoint& p = dwell.point;
    json point = {{"amplitude_m", p.amplitude_m},
                  {"frequency_hz", p.frequency_hz},
                  {"k_n_per_m", p.stiffness_n_per_m.real()},
                  {"k2_n_per_m", p.stiffness_n_per_m.imag()},
                  {"flags", p.flags}};
    if (dwell.signals) {
      point["first_line"] = dwell.signals->first_line;
      point["samples"] = dwell.signals->time_s.size();
    }
    points.push_back(std::move(point));
  }
  json metadata = json::object();
  for (const auto& [key, value] : run.metadata)
    metadata[key] = value;
  json files = json::array();
  for (const auto& f : run.files)
    files.push_back({{"name", f.name}, {"dwells", f.dwells}, {"rows", f.rows}});
  return {{"profile", std::move(profile)},
          {"kind", import_kind_name(run.kind)},
          {"format", run.format},
          {"columns", std::move(columns)},
          {"row_columns", std::move(row_columns)},
          {"rows", std::move(rows)},
          {"row_count", run.row_count},
          {"dwell_count", run.dwells.size()},
          {"flagged", run.flagged},
          {"points", std::move(points)},
          {"metadata", std::move(metadata)},
          {"files", std::move(files)}};
}

json rig_profile_entry_json(const NamedRigProfile& named) {
  const RigProfile& p = named.profile;
  json out = {{"name", p.name},
              {"built_in", named.built_in},
              {"kind", import_kind_name(p.kind)},
              {"description", p.description},
              {"files_make_one_run", files_are_parts_of_a_run(p)},
              {"profile", rig_profile_to_json(p)},
              {"created_at", nullptr},
              {"updated_at", nullptr}};
  if (named.record) {
    out["created_at"] = iso_time(named.record->created_at);
    out["updated_at"] = iso_time(named.record->updated_at);
  }
  return out;
}

json rig_profile_list_json(db::Store* store, const QueryParameters& query, std::string_view path) {
  const db::PageRequest page = id_page_from(query);
  const auto profiles = rig_profiles_of(store);
  const auto total = static_cast<std::int64_t>(profiles.size());
  json rows = json::array();
  for (std::int64_t i = page.offset; i < std::min(total, page.offset + page.limit); ++i)
    rows.push_back(rig_profile_entry_json(profiles[static_cast<std::size_t>(i)]));
  json next = nullptr;
  if (page.offset + page.limit < total) {
    next = std::string(path) + "?limit=" + std::to_string(page.limit) +
           "&offset=" + std::to_string(page.offset + page.limit);
  }
  return {{"profiles", std::move(rows)},
          {"total", total},
          {"limit", page.limit},
          {"offset", page.offset},
          {"next", std::move(next)}};
}

RigProfile rig_profile_to_store(const json& body, std::string_view name, std::string_view where) {
  json document = body;
  if (document.is_object() && !document.contains("name")) document["name"] = std::string(name);
  RigProfile profile = rig_profile_from_json(document, where);
  if (profile.name != name) {
    throw InvalidInput(std::string(where) + ": name " + hem::quoted(profile.name) +
                       " is not the path's " + hem::quoted(name));
  }
  for (const auto& builtin : builtin_rig_profiles()) {
    if (builtin.name == name) {
      throw InvalidInput(std::string(where) + ": name " + hem::quoted(name) +
                         " is a built-in profile's; store a copy under another name");
    }
  }
  return profile;
}

std::string stored_rig_profile_text(const RigProfile& profile) {
  return dump_json(rig_profile_to_json(profile));
}

}  // namespace hem::server::services
