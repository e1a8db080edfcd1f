#pragma once
// Stored records as the API's JSON, for the REST handlers and the `hem samples` command alike.

#include <nlohmann/json.hpp>
#include <string>

#include "hem_db/records.hpp"

namespace hem::server::services {

// ISO 8601 UTC with milliseconds, e.g. 2026-12-12T11:59:55.123Z.
std::string iso_time(db::Timestamp t);
nlohmann::json sample_json(const db::Sample& sample);
// The sample with its run count and last change, as the list shows it.
nlohmann::json sample_summary_json(const db::SampleSummary& summary);
nlohmann::json run_summary_json(const db::RunSummary& run);

}  // namespace hem::server::services
