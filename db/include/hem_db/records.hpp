#pragma once
// What hem_db stores, as plain values in SI units: samples, runs with their dwells, and the
// documents computed from them (identifications, models, diagnoses). "New..." structs are what a
// caller gives; the others are what it gets back (with id and times).
//
// Mount parameters: each hem-params v1 field is a REAL column of its own (NULL = not given), so
// the values come back exactly. The "effects" object is stored as the caller's JSON text
// (`effects_json`), because hem_db has no JSON; `PartialMountParams::effects` must be left empty
// (a non-empty one is refused rather than silently dropped). Result documents and model
// parameters are likewise the caller's JSON text, stored verbatim.

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "hem/measurement/measurement.hpp"
#include "hem/model/params.hpp"
#include "hem/model/presets.hpp"

namespace hem::db {

using Id = std::int64_t;
// UTC, stored as Unix milliseconds.
using Timestamp = std::chrono::sys_time<std::chrono::milliseconds>;

// ---- samples ----------------------------------------------------------------------------------

struct NewSample {
  std::string name;  // any non-empty text, stored verbatim
  MountKind kind = MountKind::inertia_track;
  std::string notes;
  PartialMountParams geometry;  // known geometry and fluid (hem-params fields); effects empty
  std::string effects_json;     // the hem-params "effects" object as text; "" = none
};

struct Sample {
  Id id = 0;
  std::string name;
  MountKind kind = MountKind::inertia_track;
  std::string notes;
  PartialMountParams geometry;  // effects always empty: see effects_json
  std::string effects_json;
  Timestamp created_at;
  Timestamp updated_at;  // of the sample's own fields (not of its runs)
};

struct SampleSummary {
  Sample sample;
  std::int64_t run_count = 0;
  // The latest of: the sample's update, its runs, identifications, models and diagnoses.
  Timestamp last_change_at;
};

// PATCH semantics: only what is set changes.
struct SamplePatch {
  std::optional<std::string> name;
  std::optional<MountKind> kind;
  std::optional<std::string> notes;
  PartialMountParams geometry;  // fields that are set replace the stored ones; effects empty
  // hem-params keys whose stored value is removed (a JSON merge-patch null); applied before
  // `geometry`.
  std::vector<std::string> geometry_keys_to_clear;
  std::optional<std::string> effects_json;
};

// ---- runs and dwells --------------------------------------------------------------------------

enum class RunSource { upload, rig };
std::string_view to_string(RunSource source);             // "upload", "rig"
RunSource run_source_from_string(std::string_view text);  // throws InvalidInput

struct NewDwell {
  // K* at (amplitude, frequency) with its uncertainties, thd, n_periods, flags and extra columns.
  // Flags must be non-empty and free of commas (they are stored comma-separated).
  FrfPoint point;
  // The time signals the point was reduced from, when the upload had them. Their amplitude and
  // frequency must equal the point's (they are stored once); the three signals have one length.
  std::optional<DwellSignals> signals;
};

struct NewRun {
  std::string protocol;  // "paper-table3", "case1", "case2", ...; "" = not known
  RunSource source = RunSource::upload;
  std::string format;           // "hem-timeseries v1" or "hem-frf v1"
  std::string file_name;        // the original file's name, as the client gave it
  std::string file_sha256_hex;  // sha256_hex() of the file's bytes
  std::int64_t file_size_bytes = 0;
  std::map<std::string, std::string> metadata;  // the file's "# key: value" lines
  std::vector<NewDwell> dwells;                 // in file order
};

struct RunSummary {
  Id id = 0;
  Id sample_id = 0;
  std::string protocol;
  RunSource source = RunSource::upload;
  std::string format;
  std::string file_name;
  std::string file_sha256_hex;
  std::int64_t file_size_bytes = 0;
  std::map<std::string, std::string> metadata;
  std::int64_t dwell_count = 0;
  Timestamp created_at;
};

struct StoredDwell {
  Id id = 0;
  std::int64_t position = 0;  // 0-based order in the run
  FrfPoint point;
  std::size_t sample_count = 0;  // length of each stored signal (0: none stored)
  // Filled only when asked for (SignalsWanted::include) and stored; amplitude and frequency are
  // the point's, first_line as uploaded.
  std::optional<DwellSignals> signals;
};

struct Run {
  RunSummary summary;
  std::vector<StoredDwell> dwells;  // in position order
};

// Time signals are large (174 dwells × 1024 samples × 3 × 8 bytes ≈ 4 MB for paper-table3);
// reading them is opt-in.
enum class SignalsWanted { omit, include };

// ---- computed results -------------------------------------------------------------------------

struct NewIdentification {
  std::string method;       // non-empty, e.g. "pim", "pim+global-fit"
  std::string result_json;  // the identify JSON (docs/formats.md), verbatim
};
struct Identification {
  Id id = 0;
  Id sample_id = 0;
  std::string method;
  std::string result_json;
  Timestamp created_at;
};

struct NewModel {
  std::string label;                    // non-empty, e.g. "identified", "extended: decoupler"
  std::string params_json;              // hem-params v1 text, effects included, verbatim
  std::optional<Id> identification_id;  // the identification it came from (same sample)
};
struct Model {
  Id id = 0;
  Id sample_id = 0;
  std::optional<Id> identification_id;  // cleared if that identification is deleted
  std::string label;
  std::string params_json;
  Timestamp created_at;
};

struct NewDiagnosis {
  std::string cause;           // non-empty: an effect id of docs/effects.md, or "none"
  std::string result_json;     // the diagnose JSON, verbatim
  std::optional<Id> model_id;  // the model diagnosed (same sample)
};
struct Diagnosis {
  Id id = 0;
  Id sample_id = 0;
  std::optional<Id> model_id;
  std::string cause;
  std::string result_json;
  Timestamp created_at;
};

// ---- pages of a list --------------------------------------------------------------------------
// A lab's store holds 10^5 samples: every list is read a page at a time, through an index
// (003_lab_scale.sql), either from an offset or after the last row of the previous page (a
// keyset cursor: its cost does not grow with the depth of the page).

inline constexpr std::int64_t kMaxPageLimit = 1000;

// The sort key of the last row of a page, for the next page of the same sort.
struct PageCursor {
  std::int64_t key_int = 0;  // a time in Unix ms, when the sort is by one
  std::string key_text;      // the name, when the sort is by it
  Id id = 0;                 // the tie-break of every sort
};

struct PageRequest {
  std::int64_t limit = 100;  // 1 ... kMaxPageLimit
  std::int64_t offset = 0;   // rows skipped (with no cursor)
  std::optional<PageCursor> after;
  bool descending = false;
};

template <typename Row>
struct Page {
  std::vector<Row> rows;
  std::int64_t total = 0;          // rows of the whole list (its filters applied)
  std::optional<PageCursor> next;  // set when rows follow this page
};

enum class SampleOrder { id, name, created, last_change };

struct SampleQuery {
  std::string name_contains;  // "" = any; case-insensitive
  std::optional<MountKind> kind;
  // Half-open ranges [from, before) of the creation and of the last change.
  std::optional<Timestamp> created_from, created_before;
  std::optional<Timestamp> changed_from, changed_before;
  std::optional<std::int64_t> min_runs;  // samples with at least this many runs
  SampleOrder order = SampleOrder::id;
  PageRequest page;
};

// ---- jobs (db/migrations/004_jobs.sql): long work a client polls, one record a job

enum class JobStatus { queued, running, done, failed };
std::string_view to_string(JobStatus status);

struct JobRecord {
  Id id = 0;
  Id sample_id = 0;
  std::string kind;  // "diagnosis"
  JobStatus status = JobStatus::queued;
  double progress = 0;  // 0-1, at the last change of status
  std::string stage;
  std::optional<Id> diagnosis_id;         // when done
  std::string error_code, error_message;  // when failed
  Timestamp created_at;
  Timestamp updated_at;
};

// A job's change of status (Store::update_job).
struct JobUpdate {
  JobStatus status = JobStatus::running;
  double progress = 0;
  std::string stage;
  std::optional<Id> diagnosis_id;
  std::string error_code, error_message;
};

// ---- rig profiles (db/migrations/005_rig_profiles.sql): a lab's own, by name

struct RigProfileRecord {
  std::string name;          // unique
  std::string profile_json;  // the server's JSON form, verbatim
  Timestamp created_at;
  Timestamp updated_at;  // of the last put
};

}  // namespace hem::db
