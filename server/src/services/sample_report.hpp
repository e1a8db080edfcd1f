#pragma once
// A sample's report, for `hem report` and GET /api/samples/{id}/report.html alike: one printable
// HTML page (A4 when printed, the browser prints it to PDF) with the sample, the provenance of
// its data (each run's file, source, protocol, upload, dwells and quality flags), its curves with
// the latest model overlaid, the fixed points, the latest identification and the latest diagnosis
// with its residual plots, findings marked. The same store gives the same bytes: the report's
// date is its data's last change, not the time it was made.

#include <string>

#include "hem_db/records.hpp"
#include "hem_db/store.hpp"

namespace hem::server::services {

// Throws NotFound for an unknown sample. Sections without data say "Not available: ...".
std::string sample_report_html(db::Store& store, db::Id sample_id);

// The Content-Security-Policy a report needs (services/report_html.hpp): no script, nothing
// loaded, its inline style by hash.
std::string sample_report_content_security_policy(const std::string& html);

}  // namespace hem::server::services
