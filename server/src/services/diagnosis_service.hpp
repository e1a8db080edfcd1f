#pragma once
// A diagnosis, for `hem diagnose` and POST /api/samples/{id}/diagnose alike: the request is
// checked and turned into the core's input at once (so that a queued job cannot fail on what
// the caller got wrong), then run. The faces only read their inputs and print the outcome.

#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "hem/diagnosis/diagnosis.hpp"
#include "hem/measurement/measurement.hpp"
#include "hem/model/params.hpp"

namespace hem::server::services {

struct DiagnosisRequest {
  std::string name;  // the sample's name or file, for messages
  PartialMountParams known;
  std::vector<FrfPoint> points;  // as measured: repeated dwells are averaged here
  // The main-rubber-only parts' points, one list a part (none, one, or several: their spread
  // then gives the part-to-part scatter).
  std::vector<std::vector<FrfPoint>> rubber_parts;
  std::vector<std::string> candidates;  // effect ids (empty: all)
  bool pairs = true;
  // The rubber parts' part-to-part scatter (relative, 1 sigma; 0: their kr and br are the
  // mount's); unset: estimated from two or more parts, else kDefaultRubberPartScatter.
  std::optional<double> part_scatter;
};

struct PreparedDiagnosis {
  DiagnosisInput input;
  DiagnosisOptions options;
};

// Throws InvalidInput naming what is missing or wrong: no points, a geometry key the diagnosis
// needs, an unknown effect id.
PreparedDiagnosis prepare_diagnosis(DiagnosisRequest request);

struct DiagnosisOutcome {
  DiagnosisReport report;
  nlohmann::json json;  // as `hem diagnose --json` prints it
};

using DiagnosisProgress = std::function<void(double fraction, const std::string& stage)>;

DiagnosisOutcome run_diagnosis(const PreparedDiagnosis& prepared,
                               const DiagnosisProgress& progress = {});

}  // namespace hem::server::services
