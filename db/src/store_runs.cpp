// Runs and their dwells: one upload is one transaction.

#include <cmath>
#include <optional>
#include <string>
#include <unordered_map>
#include <utility>

#include "hem/support/error.hpp"
#include "hem/support/units.hpp"
#include "hem_db/signal_blob.hpp"
#include "hem_db/store.hpp"
#include "hem_db/time_codec.hpp"
#include "hem_db/transaction.hpp"
#include "page_of_sample.hpp"
#include "store_detail.hpp"

namespace hem::db {

std::string_view to_string(RunSource source) {
  return source == RunSource::rig ? "rig" : "upload";
}

RunSource run_source_from_string(std::string_view text) {
  if (text == "upload") return RunSource::upload;
  if (text == "rig") return RunSource::rig;
  std::string message = "unknown run source '";
  message.append(text).append("' (expected upload or rig)");
  throw hem::InvalidInput(message);
}

namespace {

constexpr std::string_view kRunColumns = R"(id, sample_id, protocol, source, format, file_name,
    file_sha256, file_size_bytes, created_at_unix_ms,
    (SELECT COUNT(*) FROM dwells WHERE dwells.run_id = runs.id))";

RunSummary read_run_summary(const Statement& row) {
  RunSummary run;
  run.id = row.column_int64(0);
  run.sample_id = row.column_int64(1);
  run.protocol = row.column_text(2);
  run.source = run_source_from_string(row.column_text(3));
  run.format = row.column_text(4);
  run.file_name = row.column_text(5);
  run.file_sha256_hex = row.column_text(6);
  run.file_size_bytes = row.column_int64(7);
  run.created_at = detail::from_unix_ms(row.column_int64(8));
  run.dwell_count = row.column_int64(9);
  return run;
}

// Columns of a dwell's point, read by read_dwell(); the signal BLOBs follow when wanted.
constexpr std::string_view kDwellColumns = R"(d.id, d.position, d.amplitude_m, d.frequency_hz,
    d.k_n_per_m, d.k2_n_per_m, d.k_uncertainty_n_per_m, d.k2_uncertainty_n_per_m, d.thd,
    d.n_periods, d.flags, d.first_line, d.sample_count)";
constexpr int kDwellColumnCount = 13;
constexpr std::string_view kSignalColumns =
    ", d.time_s, d.displacement_m, d.force_n, d.time_s_packed";

std::vector<std::string> split_flags(const std::string& text) {
  std::vector<std::string> flags;
  for (std::size_t begin = 0; begin < text.size();) {
    const std::size_t end = std::min(text.find(',', begin), text.size());
    flags.push_back(text.substr(begin, end - begin));
    begin = end + 1;
  }
  return flags;
}

StoredDwell read_dwell(const Statement& row, SignalsWanted signals) {
  StoredDwell dwell;
  dwell.id = row.column_int64(0);
  dwell.position = row.column_int64(1);
  FrfPoint& point = dwell.point;
  point.amplitude_m = row.column_double(2);
  point.frequency_hz = row.column_double(3);
  point.stiffness_n_per_m = {row.column_double(4), row.column_double(5)};
  point.k_uncertainty_n_per_m = row.column_optional_double(6);
  point.k2_uncertainty_n_per_m = row.column_optional_double(7);
  point.thd = row.column_optional_double(8);
  point.n_periods = row.column_optional_double(9);
  point.flags = split_flags(row.column_text(10));
  const auto first_line = static_cast<std::size_t>(row.column_int64(11));
  dwell.sample_count = static_cast<std::size_t>(row.column_int64(12));
  if (signals == SignalsWanted::include && !row.is_null(kDwellColumnCount + 1)) {
    DwellSignals& stored = dwell.signals.emplace();
    stored.amplitude_m = point.amplitude_m;
    stored.frequency_hz = point.frequency_hz;
    stored.first_line = first_line;
    if (row.is_null(kDwellColumnCount)) {  // packed (time_codec.hpp)
      stored.time_s = unpack_times(row.column_blob_view(kDwellColumnCount + 3), dwell.sample_count);
    } else {
      stored.time_s = decode_float64_le(row.column_blob_view(kDwellColumnCount));
    }
    stored.displacement_m = decode_float64_le(row.column_blob_view(kDwellColumnCount + 1));
    stored.force_n = decode_float64_le(row.column_blob_view(kDwellColumnCount + 2));
  }
  return dwell;
}

std::string dwell_context(std::size_t position, const FrfPoint& point) {
  std::string context = "dwell ";
  context.append(std::to_string(position + 1));
  context.append(" (").append(std::to_string(units::m_to_mm(point.amplitude_m))).append(" mm, ");
  context.append(std::to_string(point.frequency_hz)).append(" Hz)");
  return context;
}

// What the schema cannot see: NaN (SQLite stores it as NULL) and infinities, commas in flags,
// and signals that disagree with their point. Ranges (positive amplitude, ...) are the schema's.
void check_dwell(const NewDwell& dwell, const std::string& context) {
  const FrfPoint& point = dwell.point;
  const auto require_finite = [&](std::string_view name, double value) {
    if (std::isfinite(value)) return;
    std::string message(name);
    message.append(" is not a finite number");
    detail::throw_invalid(context, message);
  };
  require_finite("amplitude_m", point.amplitude_m);
  require_finite("frequency_hz", point.frequency_hz);
  require_finite("k_n_per_m", point.stiffness_n_per_m.real());
  require_finite("k2_n_per_m", point.stiffness_n_per_m.imag());
  const std::pair<std::string_view, const std::optional<double>*> optionals[] = {
      {"k_uncertainty_n_per_m", &point.k_uncertainty_n_per_m},
      {"k2_uncertainty_n_per_m", &point.k2_uncertainty_n_per_m},
      {"thd", &point.thd},
      {"n_periods", &point.n_periods}};
  for (const auto& [name, value] : optionals)
    if (value->has_value()) require_finite(name, **value);
  for (const auto& [name, value] : point.extra)
    require_finite(name, value);
  for (const auto& flag : point.flags)
    if (flag.empty() || flag.find(',') != std::string::npos)
      detail::throw_invalid(context, "flag '" + flag + "' is empty or contains a comma");
  if (!dwell.signals) return;
  const DwellSignals& signals = *dwell.signals;
  if (signals.amplitude_m != point.amplitude_m || signals.frequency_hz != point.frequency_hz)
    detail::throw_invalid(context, "the signals' amplitude and frequency differ from the point's");
  if (signals.displacement_m.size() != signals.time_s.size() ||
      signals.force_n.size() != signals.time_s.size())
    detail::throw_invalid(context, "time, displacement and force signals differ in length");
}

std::string join_flags(const std::vector<std::string>& flags) {
  std::string text;
  for (const auto& flag : flags) {
    if (!text.empty()) text.push_back(',');
    text.append(flag);
  }
  return text;
}

std::map<std::string, std::string> read_metadata(Statement& metadata_of_run, Id run_id) {
  metadata_of_run.reset();
  metadata_of_run.bind_int64(1, run_id);
  std::map<std::string, std::string> metadata;
  while (metadata_of_run.step())
    metadata.emplace(metadata_of_run.column_text(0), metadata_of_run.column_text(1));
  return metadata;
}

constexpr std::string_view kMetadataOfRun =
    "SELECT key, value FROM run_metadata WHERE run_id = ? ORDER BY key";

// Fills FrfPoint::extra from rows (dwell_id, name, value).
template <typename PointOfDwell>
void read_extras(Statement& extras, PointOfDwell&& point_of_dwell) {
  while (extras.step())
    point_of_dwell(extras.column_int64(0))
        .extra.emplace(extras.column_text(1), extras.column_double(2));
}

}  // namespace

RunSummary Store::add_run(Id sample_id, const NewRun& new_run) {
  // Everything below or nothing: any throw before commit() rolls the whole upload back.
  Transaction transaction(connection_);
  require_sample(sample_id);
  std::string run_context = "run '";
  run_context.append(new_run.file_name).append("'");

  RunSummary summary;
  summary.sample_id = sample_id;
  summary.protocol = new_run.protocol;
  summary.source = new_run.source;
  summary.format = new_run.format;
  summary.file_name = new_run.file_name;
  summary.file_sha256_hex = new_run.file_sha256_hex;
  summary.file_size_bytes = new_run.file_size_bytes;
  summary.metadata = new_run.metadata;
  summary.dwell_count = static_cast<std::int64_t>(new_run.dwells.size());
  summary.created_at = detail::now();

  try {
    auto insert_run = connection_.prepare(
        "INSERT INTO runs (sample_id, protocol, source, format, file_name, file_sha256, "
        "file_size_bytes, created_at_unix_ms) VALUES (?, ?, ?, ?, ?, ?, ?, ?)");
    insert_run.bind_int64(1, sample_id)
        .bind_text(2, summary.protocol)
        .bind_text(3, to_string(summary.source))
        .bind_text(4, summary.format)
        .bind_text(5, summary.file_name)
        .bind_text(6, summary.file_sha256_hex)
        .bind_int64(7, summary.file_size_bytes)
        .bind_int64(8, detail::to_unix_ms(summary.created_at));
    insert_run.run();
    summary.id = connection_.last_insert_rowid();

    auto insert_metadata =
        connection_.prepare("INSERT INTO run_metadata (run_id, key, value) VALUES (?, ?, ?)");
    for (const auto& [key, value] : summary.metadata) {
      insert_metadata.reset();
      insert_metadata.bind_int64(1, summary.id).bind_text(2, key).bind_text(3, value);
      insert_metadata.run();
    }
  } catch (const hem::InvalidInput& error) {
    detail::throw_invalid(run_context, error.what());
  }

  auto insert_dwell = connection_.prepare(
      "INSERT INTO dwells (run_id, position, amplitude_m, frequency_hz, k_n_per_m, k2_n_per_m, "
      "k_uncertainty_n_per_m, k2_uncertainty_n_per_m, thd, n_periods, flags, first_line, "
      "sample_count, time_s, displacement_m, force_n, time_s_packed) "
      "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
  auto insert_extra =
      connection_.prepare("INSERT INTO dwell_extras (dwell_id, name, value) VALUES (?, ?, ?)");
  for (std::size_t position = 0; position < new_run.dwells.size(); ++position) {
    const NewDwell& dwell = new_run.dwells[position];
    const FrfPoint& point = dwell.point;
    const std::string context = run_context + ", " + dwell_context(position, point);
    check_dwell(dwell, context);
    try {
      insert_dwell.reset();
      insert_dwell.bind_int64(1, summary.id)
          .bind_int64(2, static_cast<std::int64_t>(position))
          .bind_double(3, point.amplitude_m)
          .bind_double(4, point.frequency_hz)
          .bind_double(5, point.stiffness_n_per_m.real())
          .bind_double(6, point.stiffness_n_per_m.imag())
          .bind_optional_double(7, point.k_uncertainty_n_per_m)
          .bind_optional_double(8, point.k2_uncertainty_n_per_m)
          .bind_optional_double(9, point.thd)
          .bind_optional_double(10, point.n_periods)
          .bind_text(11, join_flags(point.flags));
      if (dwell.signals) {
        const DwellSignals& signals = *dwell.signals;
        insert_dwell.bind_int64(12, static_cast<std::int64_t>(signals.first_line))
            .bind_int64(13, static_cast<std::int64_t>(signals.time_s.size()))
            .bind_blob(15, encode_float64_le(signals.displacement_m))
            .bind_blob(16, encode_float64_le(signals.force_n));
        // The times packed (time_codec.hpp) where that is smaller: 1 byte a sample on a rig's
        // uniform clock; float64 for a clock so irregular that it packs no smaller.
        auto packed = pack_times(signals.time_s);
        if (packed.size() < 8 * signals.time_s.size())
          insert_dwell.bind_blob(17, packed);
        else
          insert_dwell.bind_blob(14, encode_float64_le(signals.time_s));
      } else {
        insert_dwell.bind_int64(12, 0).bind_int64(13, 0);  // 14-17 stay NULL
      }
      insert_dwell.run();
      const Id dwell_id = connection_.last_insert_rowid();
      for (const auto& [name, value] : point.extra) {
        insert_extra.reset();
        insert_extra.bind_int64(1, dwell_id).bind_text(2, name).bind_double(3, value);
        insert_extra.run();
      }
    } catch (const hem::InvalidInput& error) {
      detail::throw_invalid(context, error.what());
    }
  }
  transaction.commit();
  return summary;
}

std::vector<RunSummary> Store::runs_of_sample(Id sample_id) {
  Transaction snapshot(connection_, TransactionMode::deferred);
  require_sample(sample_id);
  auto statement = connection_.prepare("SELECT " + std::string(kRunColumns) +
                                       " FROM runs WHERE sample_id = ? ORDER BY id");
  statement.bind_int64(1, sample_id);
  auto metadata_of_run = connection_.prepare(kMetadataOfRun);
  std::vector<RunSummary> runs;
  while (statement.step()) {
    RunSummary run = read_run_summary(statement);
    run.metadata = read_metadata(metadata_of_run, run.id);
    runs.push_back(std::move(run));
  }
  return runs;
}

Page<RunSummary> Store::runs_of_sample(Id sample_id, const PageRequest& page) {
  Transaction snapshot(connection_, TransactionMode::deferred);
  require_sample(sample_id);
  auto runs =
      detail::page_of_sample(connection_, "SELECT " + std::string(kRunColumns) + " FROM runs ",
                             "runs", sample_id, page, read_run_summary);
  auto metadata_of_run = connection_.prepare(kMetadataOfRun);
  for (RunSummary& run : runs.rows)
    run.metadata = read_metadata(metadata_of_run, run.id);
  return runs;
}

Run Store::run(Id run_id, SignalsWanted signals) {
  // One snapshot, so that the dwells belong to the run read (a delete in between is not seen).
  Transaction snapshot(connection_, TransactionMode::deferred);
  Run run;
  {
    auto statement =
        connection_.prepare("SELECT " + std::string(kRunColumns) + " FROM runs WHERE id = ?");
    statement.bind_int64(1, run_id);
    if (!statement.step()) detail::throw_not_found("run", run_id);
    run.summary = read_run_summary(statement);
  }
  auto metadata_of_run = connection_.prepare(kMetadataOfRun);
  run.summary.metadata = read_metadata(metadata_of_run, run_id);

  std::string sql = "SELECT ";
  sql.append(kDwellColumns);
  if (signals == SignalsWanted::include) sql.append(kSignalColumns);
  sql.append(" FROM dwells AS d WHERE d.run_id = ? ORDER BY d.position");
  auto dwells = connection_.prepare(sql);
  dwells.bind_int64(1, run_id);
  std::unordered_map<Id, std::size_t> index_of_dwell;
  while (dwells.step()) {
    run.dwells.push_back(read_dwell(dwells, signals));
    index_of_dwell.emplace(run.dwells.back().id, run.dwells.size() - 1);
  }

  auto extras = connection_.prepare(
      "SELECT e.dwell_id, e.name, e.value FROM dwell_extras AS e JOIN dwells AS d "
      "ON d.id = e.dwell_id WHERE d.run_id = ?");
  extras.bind_int64(1, run_id);
  read_extras(extras, [&](Id dwell_id) -> FrfPoint& {
    return run.dwells[index_of_dwell.at(dwell_id)].point;
  });
  return run;
}

std::vector<FrfPoint> Store::frf_points_of_sample(Id sample_id) {
  Transaction snapshot(connection_, TransactionMode::deferred);
  require_sample(sample_id);
  auto dwells = connection_.prepare("SELECT " + std::string(kDwellColumns) +
                                    " FROM dwells AS d JOIN runs AS r ON r.id = d.run_id"
                                    " WHERE r.sample_id = ? ORDER BY r.id, d.position");
  dwells.bind_int64(1, sample_id);
  std::vector<FrfPoint> points;
  std::unordered_map<Id, std::size_t> index_of_dwell;
  while (dwells.step()) {
    StoredDwell dwell = read_dwell(dwells, SignalsWanted::omit);
    index_of_dwell.emplace(dwell.id, points.size());
    points.push_back(std::move(dwell.point));
  }

  auto extras = connection_.prepare(
      "SELECT e.dwell_id, e.name, e.value FROM dwell_extras AS e JOIN dwells AS d "
      "ON d.id = e.dwell_id JOIN runs AS r ON r.id = d.run_id WHERE r.sample_id = ?");
  extras.bind_int64(1, sample_id);
  read_extras(extras,
              [&](Id dwell_id) -> FrfPoint& { return points[index_of_dwell.at(dwell_id)]; });
  return points;
}

}  // namespace hem::db
