#pragma once
// JSON of a diagnosis (docs/formats.md, `hem diagnose --json`): the stable keys cause,
// ranking, baseline, extended, gain, summary, and beyond them causes, pairs, findings, notes,
// describing_function, folds and the series a plot needs (values in N/mm). Shared by the
// command line and the REST job, so both give the same document.

#include <nlohmann/json.hpp>

#include "hem/diagnosis/diagnosis.hpp"

namespace hem::server {

nlohmann::json diagnosis_json(const DiagnosisReport& report);

}  // namespace hem::server
