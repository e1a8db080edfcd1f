// The report's first sections: the sample (kind, geometry, notes) and the provenance of its data
// (each run's file, source, protocol, upload time, dwells and quality flags, and the flagged
// dwells by amplitude and frequency), as a test report of a rig's software gives them.

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <tuple>

#include "hem/io/frf_csv.hpp"
#include "hem/io/text.hpp"
#include "hem/model/presets.hpp"
#include "hem/support/units.hpp"
#include "services/display_numbers.hpp"
#include "services/report_sections.hpp"

namespace hem::server::services::report {
namespace {

// The flagged dwells listed at most: the table stays a page or two on a lab's worst file; the
// rest are counted, and GET /api/runs/{id} has every one.
constexpr std::size_t kMaxFlaggedDwellsListed = 60;
// A file's "# key: value" lines shown per run, each value cut to an excerpt.
constexpr std::size_t kMaxMetadataShown = 8;

std::string kind_text(MountKind kind) {
  // As the dashboard names them (web/js/format.js), with the id.
  static const std::map<std::string, std::string, std::less<>> labels{
      {"rubber", "main rubber only"},
      {"inertia_track", "inertia track"},
      {"orifice", "orifice"},
      {"orifice_plate", "orifice + disturbing plate"},
      {"track_decoupler", "track + decoupler"},
      {"track_decoupler_plate", "track + decoupler + plate"}};
  const std::string id(to_string(kind));
  const auto it = labels.find(id);
  return it == labels.end() ? id : it->second + " (" + id + ")";
}

Html geometry_text(const PartialMountParams& geometry) {
  std::string out;
  for (const auto key : params_keys()) {
    const auto& value = field_by_key(geometry, key);
    if (!value) continue;
    const DisplayUnit u = display_unit(key);
    out += (out.empty() ? "" : ", ") + u.label + " " + compact(*value * u.scale, 6) + " " + u.unit;
  }
  return out.empty() ? not_available("no geometry stored") : text(out);
}

Html effects_text(const std::string& effects_json) {
  if (effects_json.empty()) return text("none");
  try {
    const auto effects = nlohmann::json::parse(effects_json);
    std::string out;
    for (const auto& [id, values] : effects.items())
      out += (out.empty() ? "" : ", ") + effect_label(id) + " (" + id + ")";
    return text(out.empty() ? "none" : out);
  } catch (const nlohmann::json::exception&) {
    return not_available("the stored effects could not be read");
  }
}

std::string amplitude_mm_text(double amplitude_m) {
  return format_number(std::round(units::m_to_mm(amplitude_m) * 1e4) / 1e4);
}

// "3 of 174: drift 2, few_periods 1", or "none of 174".
std::string flag_counts(const std::vector<FrfPoint>& points) {
  std::map<std::string, int> by_flag;
  std::size_t flagged = 0;
  for (const auto& p : points) {
    flagged += !p.flags.empty();
    for (const auto& f : p.flags)
      ++by_flag[f];
  }
  if (flagged == 0) return "none of " + std::to_string(points.size());
  std::string out = std::to_string(flagged) + " of " + std::to_string(points.size()) + ":";
  for (const auto& [flag, n] : by_flag)
    out += (out.back() == ':' ? " " : ", ") + flag + " " + std::to_string(n);
  return out;
}

Html file_cell(const db::RunSummary& run) {
  Html cell = text(run.file_name.empty() ? "(no file name)" : run.file_name);
  std::string details = "SHA-256 " + run.file_sha256_hex.substr(0, 16) + "\u2026";
  if (run.file_size_bytes > 0) details += ", " + std::to_string(run.file_size_bytes) + " bytes";
  cell += element("div", "class=\"mono\"", text(details));
  // The file's "# key: value" lines, each value cut to an excerpt (a rig run's truth is a whole
  // hem-params document).
  std::string metadata;
  std::size_t shown = 0;
  for (const auto& [key, value] : run.metadata) {
    if (shown++ == kMaxMetadataShown) {
      metadata += "; and " + std::to_string(run.metadata.size() - kMaxMetadataShown) + " more";
      break;
    }
    metadata += (metadata.empty() ? "# " : "; # ") + key + ": " + excerpt(value, 40);
  }
  if (!metadata.empty()) cell += element("div", "class=\"mono\"", text(metadata));
  return cell;
}

}  // namespace

Html sample_section(const ReportData& data) {
  const db::Sample& s = data.sample;
  std::vector<std::pair<std::string, Html>> lines{
      {"name", text(s.name)},
      {"id", text(id_text(s.id))},
      {"kind", text(kind_text(s.kind))},
      {"geometry and fluid", geometry_text(s.geometry)},
      {"effects stored with it", effects_text(s.effects_json)},
      {"created", text(people_time(s.created_at))},
      {"last change of its data", text(people_time(data.as_of))},
  };
  lines.emplace_back("notes", s.notes.empty()
                                  ? text("none")
                                  : element("div", "class=\"user-text\"", text(s.notes)));
  return section("sample", "1 Sample", facts(lines));
}

Html provenance_section(const ReportData& data) {
  if (data.runs.empty()) {
    return section("provenance", "2 Provenance of the data",
                   not_available("the sample has no runs yet (upload its measurements)"));
  }
  std::size_t dwells = 0, flagged = 0;
  std::vector<std::vector<Html>> rows;
  for (std::size_t i = 0; i < data.runs.size(); ++i) {
    const db::RunSummary& run = data.runs[i];
    const auto& points = data.run_points[i];
    dwells += points.size();
    flagged += static_cast<std::size_t>(std::count_if(
        points.begin(), points.end(), [](const FrfPoint& p) { return !p.flags.empty(); }));
    std::set<double> amplitudes;
    for (const auto& p : points)
      amplitudes.insert(p.amplitude_m);
    rows.push_back({text(id_text(run.id)), file_cell(run),
                    text(std::string(db::to_string(run.source)) + ", " + run.format),
                    text(run.protocol.empty() ? "not given" : run.protocol),
                    text(people_time(run.created_at)),
                    text(std::to_string(run.dwell_count) + " (" +
                         std::to_string(amplitudes.size()) + " amplitudes)"),
                    text(flag_counts(points))});
  }
  Html body = element(
      "p", "",
      text(std::to_string(data.runs_total) + (data.runs_total == 1 ? " run, " : " runs, ") +
           std::to_string(dwells) + " dwells, " + std::to_string(flagged) +
           " with quality flags (a flag does not stop the estimate; it says why a dwell deserves "
           "a second look: docs/formats.md)."));
  if (static_cast<std::int64_t>(data.runs.size()) < data.runs_total) {
    body += not_available("runs after the first " + std::to_string(data.runs.size()) +
                          " in this report (GET /api/samples/{id}/runs lists them all)");
  }
  body += table({{"run"},
                 {"file"},
                 {"source, format"},
                 {"protocol"},
                 {"uploaded"},
                 {"dwells", true},
                 {"quality flags"}},
                rows, {.may_break = true});

  // The flagged dwells, by amplitude and frequency.
  std::vector<std::tuple<double, double, db::Id, const FrfPoint*>> listed;
  for (std::size_t i = 0; i < data.runs.size(); ++i) {
    for (const auto& p : data.run_points[i]) {
      if (!p.flags.empty()) listed.emplace_back(p.amplitude_m, p.frequency_hz, data.runs[i].id, &p);
    }
  }
  std::sort(listed.begin(), listed.end(), [](const auto& a, const auto& b) {
    return std::tie(std::get<0>(a), std::get<1>(a), std::get<2>(a)) <
           std::tie(std::get<0>(b), std::get<1>(b), std::get<2>(b));
  });
  body += element("h3", "", text("Flagged dwells"));
  if (listed.empty()) {
    body += element("p", "", text("No dwell carries a quality flag."));
  } else {
    std::vector<std::vector<Html>> flag_rows;
    for (std::size_t i = 0; i < listed.size() && i < kMaxFlaggedDwellsListed; ++i) {
      const auto& [amplitude, frequency, run_id, point] = listed[i];
      std::string flags;
      for (const auto& f : point->flags)
        flags += (flags.empty() ? "" : ", ") + f;
      flag_rows.push_back({text(amplitude_mm_text(amplitude)), text(compact(frequency, 6)),
                           text(id_text(run_id)), text(flags)});
    }
    body += table({{"amplitude (mm)", true}, {"frequency (Hz)", true}, {"run"}, {"flags"}},
                  flag_rows, {.may_break = true, .full_width = false});
    if (listed.size() > kMaxFlaggedDwellsListed) {
      body += element("p", "class=\"na\"",
                      text("and " + std::to_string(listed.size() - kMaxFlaggedDwellsListed) +
                           " more flagged dwells (GET /api/runs/{id} lists every dwell)."));
    }
  }
  return section("provenance", "2 Provenance of the data", body);
}

}  // namespace hem::server::services::report
