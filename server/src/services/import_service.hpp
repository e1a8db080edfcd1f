#pragma once
// Import of measured files, hem's own formats or a rig's (docs/formats.md, "Rig profiles"), for
// `hem import` and the REST API alike (POST /api/import/preview, POST /api/samples/{id}/runs,
// /api/profiles): which profile reads the files (named, or detected where one alone matches),
// the files read into one run's dwells, the preview of what was read, and the profiles a lab
// has (hem's built-in ones and the store's). The same files and profile give the same points
// both ways.

#include <cstddef>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "hem/io/csv_reader.hpp"
#include "hem/io/rig_import.hpp"
#include "hem/io/rig_profile.hpp"
#include "hem/support/error.hpp"
#include "hem_db/records.hpp"
#include "hem_db/store.hpp"
#include "services/list_service.hpp"
#include "services/measured_run.hpp"

namespace hem::server::services {

// The name that chooses hem's own formats (hem-timeseries v1, hem-frf v1) where a profile's
// name goes; no profile may take it.
inline constexpr std::string_view kHemFormatsName = "hem";
// Files of one run: a paper-table3 test written one file per dwell is 174.
inline constexpr std::size_t kMaxImportFiles = 1000;
// Rows a preview shows.
inline constexpr std::size_t kPreviewRows = 10;

// A file to import: its name (for messages and the run) and its text, which the caller keeps
// (an upload's body, a command's file read in).
struct ImportFile {
  std::string name;
  std::string_view text;
};

// A profile a lab can choose: hem's built-in ones, or the store's.
struct NamedRigProfile {
  RigProfile profile;
  bool built_in = false;
  std::optional<db::RigProfileRecord> record;  // a stored one's
};

// hem's built-in profiles, then the store's by name (none without a store: `hem import` without
// --db). A stored profile that no longer reads is an InvalidInput naming it.
std::vector<NamedRigProfile> rig_profiles_of(db::Store* store);
// The profile of that name; NotFound (naming the profiles there are) if there is none.
NamedRigProfile find_rig_profile(db::Store* store, std::string_view name);

// What reads the files: a rig profile, or hem's own formats.
struct ChosenProfile {
  std::optional<NamedRigProfile> rig;  // none: hem's own formats
  bool detected = false;               // found from the file, not named
  [[nodiscard]] std::string name() const;
};

// Detection found a profile's header row in the file, and that profile cannot read the file
// (a unit other than its own, a bad first row): the message is the profile's error.
class ProfileCannotRead : public InvalidInput {
 public:
  ProfileCannotRead(const std::string& message, std::string profile)
      : InvalidInput(message), profile_(std::move(profile)) {}
  [[nodiscard]] const std::string& profile() const { return profile_; }

 private:
  std::string profile_;
};

// `requested`: a profile's name, kHemFormatsName, or empty: detected from the first file, hem's
// own formats first, else the one profile that reads it. Throws NotFound for an unknown name,
// ProfileCannotRead when the file has the header of a profile that does not read it, and
// InvalidInput when no profile or several match (naming them).
ChosenProfile choose_profile(std::string_view requested, std::string_view first_text,
                             db::Store* store);

struct ImportOptions {
  CsvReaderOptions csv;  // each file's size limit
};

struct ImportedFile {
  std::string name;
  std::size_t dwells = 0;
  std::size_t rows = 0;
};

// A row of the preview: its file (index into ImportedRun::files) and what was read.
struct PreviewRow {
  std::size_t file = 0;
  RigRow row;
};

struct ImportedRun {
  ChosenProfile profile;
  CsvFormat kind = CsvFormat::frf;
  std::string format;    // "hem-timeseries v1", "hem-frf v1" or "rig profile NAME"
  CsvMetadata metadata;  // every file's, each key once (the first file that gives it)
  std::vector<MeasuredDwell> dwells;
  int flagged = 0;                      // dwells the reduction flagged
  std::vector<RigColumnFound> columns;  // where the first file gave each quantity
  std::vector<PreviewRow> first_rows;   // the first kPreviewRows data rows
  std::size_t row_count = 0;
  std::vector<ImportedFile> files;

  [[nodiscard]] std::vector<FrfPoint> points() const;
};

// Reads every file with the profile into one run (several files: one file per dwell, or per
// amplitude), time signals kept (an upload stores them, `hem import --out` writes them). Throws
// InvalidInput naming the file (when there are several), line and column of the first bad value, or
// a run with no data rows; nothing is read past it.
ImportedRun import_files(std::span<const ImportFile> files, const ChosenProfile& profile,
                         const ImportOptions& options = {});

// The run as it is stored: protocol given, else the files' `protocol` metadata; file name the
// files' names; the SHA-256 and size of their bytes one after the other.
db::NewRun new_run_from(ImportedRun&& run, std::span<const ImportFile> files, std::string protocol);

// What POST /api/import/preview answers and `hem import --preview --json` prints: the profile
// (name, built_in, detected), kind, format, where each quantity was read, the first rows in SI
// (row_columns name them), counts, every dwell's point, the metadata and the files.
nlohmann::json import_preview_json(const ImportedRun& run);

// One profile as the API lists it: name, built_in, kind, description, files_make_one_run, its
// JSON form (`profile`), and a stored one's created_at and updated_at.
nlohmann::json rig_profile_entry_json(const NamedRigProfile& profile);
// GET /api/profiles and `hem profiles --json`: {profiles, total, limit, offset, next}.
nlohmann::json rig_profile_list_json(db::Store* store, const QueryParameters& query,
                                     std::string_view path = "/api/profiles");

// A profile from its JSON form, to be stored as `name` (a body's own name, when it gives one,
// must be that): the JSON's checks, and InvalidInput for hem's name or a built-in's (a built-in
// is changed by storing a copy under another name).
RigProfile rig_profile_to_store(const nlohmann::json& body, std::string_view name,
                                std::string_view where);
// The text the store keeps for a profile.
std::string stored_rig_profile_text(const RigProfile& profile);

}  // namespace hem::server::services
