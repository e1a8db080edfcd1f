#include "services/sample_report.hpp"

#include <algorithm>
#include <utility>

#include "services/report_html.hpp"
#include "services/report_sections.hpp"

namespace hem::server::services {
namespace {

using report::Html;

// Everything the report shows, read once. The runs first, then their points: a run uploaded
// between the two reads adds points after the listed runs', which are left out, so that the
// plots show what the provenance lists.
report::ReportData read_report_data(db::Store& store, db::Id id) {
  report::ReportData data;
  data.sample = store.sample(id);
  db::PageRequest runs_page;
  runs_page.limit = db::kMaxPageLimit;
  const db::Page<db::RunSummary> runs = store.runs_of_sample(id, runs_page);
  data.runs = runs.rows;
  data.runs_total = runs.total;
  std::vector<FrfPoint> points = store.frf_points_of_sample(id);
  std::size_t next = 0;
  for (const auto& run : data.runs) {
    const auto count = std::min(
        static_cast<std::size_t>(std::max<std::int64_t>(run.dwell_count, 0)), points.size() - next);
    data.run_points.emplace_back(points.begin() + static_cast<std::ptrdiff_t>(next),
                                 points.begin() + static_cast<std::ptrdiff_t>(next + count));
    next += count;
  }
  points.resize(next);
  data.points = std::move(points);
  data.model = store.latest_model_of_sample(id);
  db::PageRequest latest;
  latest.limit = 1;
  latest.descending = true;
  if (auto page = store.identifications_of_sample(id, latest); !page.rows.empty()) {
    data.identification = std::move(page.rows.front());
  }
  if (auto page = store.diagnoses_of_sample(id, latest); !page.rows.empty()) {
    data.diagnosis = std::move(page.rows.front());
  }
  data.as_of = std::max(data.sample.created_at, data.sample.updated_at);
  for (const auto& run : data.runs)
    data.as_of = std::max(data.as_of, run.created_at);
  if (data.model) data.as_of = std::max(data.as_of, data.model->created_at);
  if (data.identification) data.as_of = std::max(data.as_of, data.identification->created_at);
  if (data.diagnosis) data.as_of = std::max(data.as_of, data.diagnosis->created_at);
  return data;
}

}  // namespace

std::string sample_report_html(db::Store& store, db::Id sample_id) {
  const report::ReportData data = read_report_data(store, sample_id);
  const std::string as_of = report::people_time(data.as_of);
  report::FigureNumbers figures;
  Html body = report::element(
      "header", "class=\"report-head\"",
      report::element("h1", "", report::text("Sample report: " + data.sample.name)) +
          report::element(
              "p", "class=\"subtitle\"",
              report::text("sample #" + std::to_string(data.sample.id) + " \u00b7 data as of " +
                           as_of + " \u00b7 hem " HEM_VERSION " (Fan & Lu 2007, docs/model.md)")));
  body += report::sample_section(data);
  body += report::provenance_section(data);
  body += report::curve_sections(data, figures);
  body += report::identification_section(data);
  body += report::diagnosis_section(data, figures);
  report::PageHead head;
  head.title = "hem report: " + data.sample.name;
  head.running_left = data.sample.name;
  head.running_right = "hem " HEM_VERSION " \u00b7 data as of " + as_of;
  return report::document(head, body);
}

std::string sample_report_content_security_policy(const std::string& html) {
  return report::content_security_policy(html);
}

}  // namespace hem::server::services
