#pragma once
// Internal to the sample report (sample_report.cpp): what it read of the store, once, and its
// sections, one file each: the sample and its provenance (report_sample.cpp), the curves and
// the fixed points (report_curves.cpp), the identification (report_identification.cpp), the
// diagnosis (report_diagnosis.cpp). A section without data says so in a "not available" line.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "hem/measurement/measurement.hpp"
#include "hem_db/records.hpp"
#include "services/report_html.hpp"

namespace hem::server::services::report {

struct ReportData {
  db::Sample sample;
  std::vector<db::RunSummary> runs;  // the first page of them, by id (upload order)
  std::int64_t runs_total = 0;
  std::vector<std::vector<FrfPoint>> run_points;  // each listed run's dwells, in position order
  std::vector<FrfPoint> points;                   // every listed run's, by run then position
  std::optional<db::Model> model;                 // the latest
  std::optional<db::Identification> identification;
  std::optional<db::Diagnosis> diagnosis;
  db::Timestamp as_of;  // the last change of any of the above: the report's date
};

// Figures are numbered through the report.
struct FigureNumbers {
  struct Number {
    std::string caption;    // "Fig. 3"
    std::string id_prefix;  // "fig3-": for the ids of its SVG (PlotSpec::id_prefix)
  };
  int next = 1;
  Number take();
};

Html sample_section(const ReportData& data);
Html provenance_section(const ReportData& data);
// The curves (the five properties as the sample page plots them) and the fixed points.
Html curve_sections(const ReportData& data, FigureNumbers& figures);
Html identification_section(const ReportData& data);
Html diagnosis_section(const ReportData& data, FigureNumbers& figures);

// "#12": how the report names a stored record.
std::string id_text(std::int64_t id);
// "2026-12-20 11:57 UTC".
std::string people_time(db::Timestamp t);
// A hem-params value in the units engineers read: {"kr", "N/mm", 1e-3} for kr_n_per_m.
struct DisplayUnit {
  std::string label, unit;
  double scale = 1;
};
DisplayUnit display_unit(std::string_view key);
// The number at `key` of a JSON object, NaN where it is missing, null or not a number.
double number_at(const nlohmann::json& object, std::string_view key);
// The effect's label from the catalogue ("drive-point mass"), the id itself if unknown.
std::string effect_label(std::string_view id);

}  // namespace hem::server::services::report
